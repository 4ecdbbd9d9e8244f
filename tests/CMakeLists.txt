find_package(GTest REQUIRED)
include(GoogleTest)

# Every test's environment (set at the end of this file). Under COVSIM_SANITIZE, dlopened
# libraries stay loaded (sanitizers/keep_loaded.cpp) so that LeakSanitizer can name Mesa's
# modules and skip only them (sanitizers/lsan.supp); leaks in our code still fail.
set(covsim_test_env
  "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/sanitizers/lsan.supp:print_suppressions=0"
  "UBSAN_OPTIONS=print_stacktrace=1")
if(COVSIM_SANITIZE)
  add_library(covsim_keep_loaded SHARED sanitizers/keep_loaded.cpp)
  # A preloaded library comes before the ASan runtime; it intercepts nothing ASan needs.
  list(APPEND covsim_test_env "LD_PRELOAD=$<TARGET_FILE:covsim_keep_loaded>"
    "ASAN_OPTIONS=verify_asan_link_order=0")
endif()

# What many test files need (support/): a file's bytes, temporary folders, child processes.
add_library(covsim_test_support STATIC support/files.cpp support/child_process.cpp)
target_include_directories(covsim_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(covsim_test_support PUBLIC GTest::gtest PRIVATE covsim_warnings)

# Fast tests of the model and of the file layer: label `unit`.
add_executable(covsim_unit_tests
  core/geometry_test.cpp
  core/neighbour_grid_test.cpp
  core/disc_grid_test.cpp
  core/uncovered_search_test.cpp
  core/reachable_test.cpp
  core/unicycle_test.cpp
  core/robot_profile_test.cpp
  core/sector_test.cpp
  core/sensing_test.cpp
  core/coverage_map_test.cpp
  core/coverage_law_test.cpp
  core/isotropic_test.cpp
  core/voronoi_test.cpp
  core/visibility_test.cpp
  core/work_pool_test.cpp
  core/placement_test.cpp
  core/avoidance_test.cpp
  core/strategy_test.cpp
  core/boustrophedon_test.cpp
  core/lawnmower_test.cpp
  core/safety_test.cpp
  core/supervisor_test.cpp
  core/statistics_test.cpp
  core/perception_test.cpp
  render/camera_math_test.cpp
  world/kinematic_world_test.cpp
  world/bullet_world_test.cpp
  io/scene_test.cpp
  io/mesh_loader_test.cpp
  io/video_test.cpp
  io/output_dir_test.cpp
  io/sweep_file_test.cpp
  io/heatmap_test.cpp
  io/heatmap_disk_test.cpp
  io/frame_panels_test.cpp
  io/plots_test.cpp
  io/npy_test.cpp
  io/camera_info_test.cpp
  io/frame_index_test.cpp
  io/depth_preview_test.cpp
  io/run_log_test.cpp
  io/summary_fields_test.cpp
  app/resources_test.cpp
  app/scene_check_test.cpp
  app/command_line_test.cpp
  app/state_check_test.cpp
  app/stretches_test.cpp
  app/chatter_test.cpp
  app/report_test.cpp
  app/render_options_test.cpp)
target_link_libraries(covsim_unit_tests PRIVATE covsim_app covsim_test_support GTest::gtest_main
  covsim_warnings yaml-cpp)
target_compile_definitions(covsim_unit_tests PRIVATE
  COVSIM_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  COVSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  COVSIM_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets")
gtest_discover_tests(covsim_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# Off-screen rendering through EGL (Mesa's llvmpipe where there is no GPU): label `render`.
add_executable(covsim_render_tests
  render/renderer_test.cpp
  render/frames_test.cpp
  render/camera_perception_test.cpp
  render/visibility_render_test.cpp)
target_link_libraries(covsim_render_tests PRIVATE covsim_app covsim_test_support GTest::gtest_main
  covsim_warnings)
target_compile_definitions(covsim_render_tests PRIVATE
  COVSIM_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  COVSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  COVSIM_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets"
  COVSIM_BINARY="$<TARGET_FILE:covsim>")
add_dependencies(covsim_render_tests covsim)
gtest_discover_tests(covsim_render_tests PROPERTIES LABELS render DISCOVERY_TIMEOUT 60)

# covsim replay's page in headless chromium (scripts/setup.sh installs it), checked on its
# screenshots with PIL: label `render`; skipped when either is absent.
find_program(covsim_system_python python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(covsim_system_python)
  add_test(NAME render.replay_chromium
    COMMAND ${covsim_system_python} ${CMAKE_CURRENT_SOURCE_DIR}/render/replay_chromium.py
      $<TARGET_FILE:covsim> ${CMAKE_CURRENT_SOURCE_DIR}/scenes/small_obstacle.yaml
      ${CMAKE_CURRENT_BINARY_DIR}/replay_chromium)
  set_tests_properties(render.replay_chromium PROPERTIES LABELS render TIMEOUT 120
    SKIP_RETURN_CODE 77 ENVIRONMENT "${covsim_test_env}")
endif()

# Whole runs in-process and through the covsim binary: label `scenario`.
add_executable(covsim_scenario_tests
  app/simulation_test.cpp
  app/controller_test.cpp
  app/simulation_occlusion_test.cpp
  app/cli_test.cpp
  app/interrupt_test.cpp
  app/sweep_plan_test.cpp
  app/sweep_emit_test.cpp
  app/sweep_runner_test.cpp
  app/sweep_test.cpp
  app/clean_test.cpp
  app/logged_cuts_test.cpp
  app/replay_test.cpp)
target_link_libraries(covsim_scenario_tests PRIVATE covsim_app covsim_test_support GTest::gtest_main
  covsim_warnings)
target_compile_definitions(covsim_scenario_tests PRIVATE
  COVSIM_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  COVSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  COVSIM_BINARY="$<TARGET_FILE:covsim>")
add_dependencies(covsim_scenario_tests covsim)
gtest_discover_tests(covsim_scenario_tests PROPERTIES LABELS scenario DISCOVERY_TIMEOUT 60)

# Each shipped scene, a short run through the binary; the outputs are checked file by file.
file(GLOB shipped_scenes CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenes/*.yaml)
foreach(scene ${shipped_scenes})
  get_filename_component(stem ${scene} NAME_WE)
  # A swarm's step costs hundreds of the paper's: its smoke run is shorter.
  set(duration 3)
  if(stem MATCHES "^swarm_")
    set(duration 1.2)
  endif()
  foreach(world bullet kinematic)
    add_test(NAME smoke.${world}.${stem}
      COMMAND ${CMAKE_COMMAND} -DCOVSIM=$<TARGET_FILE:covsim> -DSCENE=${scene} -DWORLD=${world}
        -DDURATION=${duration} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/smoke/${world}/${stem}
        -P ${CMAKE_CURRENT_SOURCE_DIR}/smoke.cmake)
    set_tests_properties(smoke.${world}.${stem} PROPERTIES LABELS "scenario;smoke" TIMEOUT 300
      ENVIRONMENT "${covsim_test_env}")
  endforeach()
endforeach()

# The fuzz target's function without libFuzzer (tests/fuzz/README.md), over the seed corpus
# and the saved findings: label `unit`, so every build replays them.
add_executable(covsim_scene_replay fuzz/scene_fuzz.cpp fuzz/replay_main.cpp)
target_link_libraries(covsim_scene_replay PRIVATE covsim_io covsim_warnings)
target_compile_definitions(covsim_scene_replay PRIVATE COVSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME fuzz.scene.replay COMMAND covsim_scene_replay ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus
  ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions)
set_tests_properties(fuzz.scene.replay PROPERTIES LABELS unit ENVIRONMENT "${covsim_test_env}")

# `cmake --install` into a scratch prefix, a program built against it with find_package(covsim),
# and the installed bin/covsim, without COVSIM_ASSET_PATH: label `install`.
add_test(NAME install.package
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DWORK=${CMAKE_CURRENT_BINARY_DIR}/install -DSCENE=${CMAKE_CURRENT_SOURCE_DIR}/scenes/small.yaml
    "-DGENERATOR=${CMAKE_GENERATOR}" "-DCXX_COMPILER=${CMAKE_CXX_COMPILER}" -DBUILD_TYPE=$<CONFIG>
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.cmake)
set_tests_properties(install.package PROPERTIES LABELS install TIMEOUT 300 ENVIRONMENT "${covsim_test_env}")

# Sweeps through the covsim binary on each engine (tests/cluster/README.md): local processes,
# GNU parallel, and a private one-node Slurm cluster the test starts and stops, with
# `covsim report` checked against the runs: label `cluster`. They need parallel, slurm-wlm,
# munge and python3 (scripts/setup.sh) and, for Slurm, root; without them they fail.
foreach(engine local parallel slurm)
  add_test(NAME cluster.sweep_${engine}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster/sweep_${engine}.sh $<TARGET_FILE:covsim>)
endforeach()
add_test(NAME cluster.slurm_harness COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster/slurm_harness.sh)
set_tests_properties(cluster.sweep_local cluster.sweep_parallel cluster.sweep_slurm
  cluster.slurm_harness PROPERTIES LABELS cluster TIMEOUT 120 ENVIRONMENT "${covsim_test_env}")

# The Python module's pytest files (tests/python/), one test each, run by the interpreter the
# module was built for: label `python` (and `render` for the one that renders). The example
# runs briefly too; test_install installs the build into a scratch prefix and test_pip
# pip-installs the checkout into a virtual environment, reusing this build (label `install`).
if(TARGET covsim_python)
  set(python_env "${covsim_test_env}" "PYTHONPATH=${COVSIM_PYTHON_DIR}" "PYTHONDONTWRITEBYTECODE=1"
    "COVSIM_BINARY=$<TARGET_FILE:covsim>" "COVSIM_BUILD_DIR=${PROJECT_BINARY_DIR}"
    "CMAKE_COMMAND=${CMAKE_COMMAND}")
  file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(file ${python_tests})
    get_filename_component(stem ${file} NAME_WE)
    set(labels python)
    if(stem STREQUAL "test_render")
      list(APPEND labels render)
    elseif(stem STREQUAL "test_install" OR stem STREQUAL "test_pip")
      list(APPEND labels install)
    endif()
    add_test(NAME python.${stem}
      COMMAND ${COVSIM_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${file}
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    # test_pip builds the module's target in this build tree (cmake --build), which may copy
    # the package's files again while another test imports them: one at a time.
    set_tests_properties(python.${stem} PROPERTIES LABELS "${labels}" TIMEOUT 300
      ENVIRONMENT "${python_env}" RESOURCE_LOCK covsim_python_package)
  endforeach()
  add_test(NAME python.example.custom_controller
    COMMAND ${COVSIM_PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/custom_controller.py
      --duration 2 --out ${CMAKE_CURRENT_BINARY_DIR}/python/custom_controller)
  set_tests_properties(python.example.custom_controller PROPERTIES LABELS python TIMEOUT 120
    ENVIRONMENT "${python_env}")
endif()

# gtest_discover_tests keeps only the first entry of a list-valued property, so the discovered
# tests get the environment from this file, which ctest includes after their lists.
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/covsim_test_env.cmake CONTENT
"foreach(list covsim_unit_tests_TESTS covsim_render_tests_TESTS covsim_scenario_tests_TESTS)
  if(\${list})
    set_tests_properties(\${\${list}} PROPERTIES ENVIRONMENT [==[${covsim_test_env}]==])
  endif()
endforeach()
")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_BINARY_DIR}/covsim_test_env.cmake)
