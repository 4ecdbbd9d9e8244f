cmake_minimum_required(VERSION 3.25)
project(covsim VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The Python module (src/python) links the static libraries into a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(COVSIM_WERROR "Treat warnings as errors" OFF)
option(COVSIM_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
# libFuzzer needs clang: cmake --preset fuzz, or CXX=clang++ cmake -DCOVSIM_FUZZ=ON (tests/fuzz/).
option(COVSIM_FUZZ "Build the scene_fuzz libFuzzer target, everything under ASan and UBSan" OFF)
if(COVSIM_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "COVSIM_FUZZ needs clang (libFuzzer): cmake --preset fuzz, or CXX=clang++")
endif()

add_library(covsim_warnings INTERFACE)
target_compile_options(covsim_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion $<$<BOOL:${COVSIM_WERROR}>:-Werror>)
if(COVSIM_SANITIZE OR COVSIM_FUZZ)
  target_compile_options(covsim_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  target_link_options(covsim_warnings INTERFACE -fsanitize=address,undefined)
endif()
if(COVSIM_FUZZ)
  # Coverage for libFuzzer. -mavx2: clang rejects the SSE clone of core's 8-lane kernels.
  target_compile_options(covsim_warnings INTERFACE -fsanitize=fuzzer-no-link -mavx2)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# Boost.Math (header-only): Student t and binomial distributions for core/statistics.
find_package(Boost 1.71 REQUIRED CONFIG)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(Threads REQUIRED)
find_package(assimp REQUIRED)
find_package(PkgConfig REQUIRED)
# Debian's BulletConfig.cmake is broken; pkg-config carries the right flags. The single-
# precision build is chosen on purpose (see src/world/bullet_convert.hpp).
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)
# Videos are encoded through FFmpeg's libraries directly (src/io/video.cpp).
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavcodec libavformat libswscale libavutil)
set(OpenGL_GL_PREFERENCE GLVND)
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
# The command line (src/app only): Debian's libcli11-dev, header-only.
find_package(CLI11 CONFIG REQUIRED)

# core: the pure model. Eigen (and threads for the footprint passes) only in its interface;
# Boost.Math is header-only and used inside statistics.cpp, so the installed library does not
# ask consumers for it.
add_library(covsim_core STATIC
  src/core/geometry.cpp
  src/core/camera.cpp
  src/core/unicycle.cpp
  src/core/robot_profile.cpp
  src/core/sector.cpp
  src/core/sensing.cpp
  src/core/coverage_map.cpp
  src/core/coverage_law.cpp
  src/core/avoidance.cpp
  src/core/strategy.cpp
  src/core/safety.cpp
  src/core/boustrophedon.cpp
  src/core/lawnmower.cpp
  src/core/supervisor.cpp
  src/core/paper_controller.cpp
  src/core/rear_turn.cpp
  src/core/isotropic_controller.cpp
  src/core/voronoi_controller.cpp
  src/core/uncovered_search.cpp
  src/core/reachable.cpp
  src/core/team.cpp
  src/core/visibility.cpp
  src/core/work_pool.cpp
  src/core/placement.cpp
  src/core/disc_grid.cpp
  src/core/neighbour_grid.cpp
  src/core/perception.cpp
  src/core/statistics.cpp)
# Headers are included as "covsim/core/sensing.hpp" here and as <covsim/core/sensing.hpp> by a
# project built against the install (include/covsim/...): a bare "core/" would collide with
# any other project's. In the build tree include/covsim is a link to src/.
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/include)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/src ${PROJECT_BINARY_DIR}/include/covsim SYMBOLIC)
target_include_directories(covsim_core PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(covsim_core PUBLIC Eigen3::Eigen PRIVATE covsim_warnings Threads::Threads
  $<BUILD_INTERFACE:Boost::headers>)
# The per-cell loops (core/lanes.hpp) use GCC vector extensions with AVX2/SSE clones. These
# flags allow the compiler min/max instructions and no errno; they never reassociate, so the
# results stay bit-identical for every vector width and thread count.
set_source_files_properties(src/core/coverage_law.cpp src/core/coverage_map.cpp PROPERTIES COMPILE_OPTIONS
  "-O3;-fno-math-errno;-fno-trapping-math;-ffinite-math-only;-fno-signed-zeros;-Wno-psabi")

# world: the physical worlds behind one interface.
add_library(covsim_world STATIC
  src/world/kinematic_world.cpp
  src/world/bullet_world.cpp)
target_link_libraries(covsim_world PUBLIC covsim_core PRIVATE covsim_warnings PkgConfig::BULLET)

# render: EGL context and the OpenGL scene renderer. EGL/GL live here only.
add_library(covsim_render STATIC
  src/render/egl_context.cpp
  src/render/shaders.cpp
  src/render/builtin_meshes.cpp
  src/render/camera_math.cpp
  src/render/renderer.cpp)
target_link_libraries(covsim_render PUBLIC covsim_core PRIVATE covsim_warnings OpenGL::OpenGL OpenGL::EGL)

# io: scene files, logs, images, plots, videos. yaml-cpp, nlohmann-json, OpenCV and libav
# (FFmpeg's libraries) live here only; nlohmann-json is header-only, so the installed library
# does not ask consumers for it.
add_library(covsim_io STATIC
  src/io/yaml_fields.cpp
  src/io/scene_keys.cpp
  src/io/scene_keys_run.cpp
  src/io/scene_keys_control.cpp
  src/io/scene_keys_safety.cpp
  src/io/scene_keys_robots.cpp
  src/io/scene_keys_outputs.cpp
  src/io/scene_read.cpp
  src/io/scene_write.cpp
  src/io/scene_overrides.cpp
  src/io/assets.cpp
  src/io/mesh_loader.cpp
  src/io/output_dir.cpp
  src/io/folder_manifest.cpp
  src/io/target_lock.cpp
  src/io/process_identity.cpp
  src/io/sweep_file.cpp
  src/io/heatmap.cpp
  src/io/frame_panels.cpp
  src/io/plots.cpp
  src/io/gnuplot.cpp
  src/io/npy.cpp
  src/io/coverage_keyframes.cpp
  src/io/replay_html.cpp
  src/io/replay_page.cpp
  src/io/camera_info.cpp
  src/io/frame_index.cpp
  src/io/depth_preview.cpp
  src/io/run_log.cpp
  src/io/png.cpp
  src/io/video.cpp
  src/io/run_results.cpp
  src/io/summary_fields.cpp
  src/io/report_plots.cpp)
target_link_libraries(covsim_io PUBLIC covsim_core PRIVATE covsim_warnings yaml-cpp assimp::assimp
  $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>
  opencv_core opencv_imgproc opencv_imgcodecs PkgConfig::LIBAV)
# The default meshes are found through the asset search path (src/io/assets.hpp): in the
# build tree at <build>/assets, copied here on every build.
add_custom_target(covsim_assets ALL
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/assets ${CMAKE_BINARY_DIR}/assets
  COMMENT "Copying assets into the build tree")
add_dependencies(covsim_io covsim_assets)
target_include_directories(covsim_io SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

# app: the run loop and the command line.
add_library(covsim_app STATIC
  src/app/simulation.cpp
  src/app/external_controller.cpp
  src/app/frames.cpp
  src/app/render_options.cpp
  src/app/camera_perception.cpp
  src/app/run.cpp
  src/app/run_summary.cpp
  src/app/run_outputs.cpp
  src/app/progress.cpp
  src/app/scene_check.cpp
  src/app/resources.cpp
  src/app/state_check.cpp
  src/app/stretches.cpp
  src/app/chatter.cpp
  src/app/report.cpp
  src/app/replay.cpp
  src/app/interrupt.cpp
  src/app/command_line.cpp
  src/app/run_command.cpp
  src/app/sweep_plan.cpp
  src/app/sweep_folder.cpp
  src/app/sweep_emit.cpp
  src/app/sweep_runner.cpp
  src/app/sweep.cpp
  src/app/clean.cpp
  src/app/cli.cpp)
# CLI11 is header-only and private to the commands' sources: kept out of the exported link
# interface, so that a consumer of covsim::app needs no CLI11.
target_link_libraries(covsim_app PUBLIC covsim_core covsim_world covsim_io covsim_render PRIVATE covsim_warnings Threads::Threads
  $<BUILD_INTERFACE:CLI11::CLI11>)

# Provenance for --version and summary.json: the version and `git describe` of the source.
execute_process(COMMAND git describe --always --dirty --tags WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  OUTPUT_VARIABLE COVSIM_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT COVSIM_GIT_DESCRIBE)
  set(COVSIM_GIT_DESCRIBE "unknown")
endif()
set_source_files_properties(src/app/cli.cpp src/app/run_summary.cpp PROPERTIES COMPILE_DEFINITIONS
  "COVSIM_VERSION=\"${PROJECT_VERSION}\";COVSIM_GIT_DESCRIBE=\"${COVSIM_GIT_DESCRIBE}\"")

add_executable(covsim src/app/main.cpp)
target_link_libraries(covsim PRIVATE covsim_app covsim_warnings)

# Install (cmake --install <build> --prefix <prefix>): bin/covsim, the static libraries, their
# headers under include/covsim/<layer>/ (consumers include "core/xxx.hpp"), the assets in
# share/covsim/assets (where bin/covsim looks, src/io/assets.cpp) and the CMake package:
# find_package(covsim) gives covsim::core, ::world, ::render, ::io, ::app (cmake/covsimConfig.cmake.in).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
foreach(layer core world render io app)
  set_target_properties(covsim_${layer} PROPERTIES EXPORT_NAME ${layer})
endforeach()
# Linked PRIVATE into the static libraries, so exported too: only its link options (the
# sanitizers' runtime under COVSIM_SANITIZE) reach a consumer.
set_target_properties(covsim_warnings PROPERTIES EXPORT_NAME warnings)
set(COVSIM_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/covsim)
set(COVSIM_INSTALL_ASSETDIR share/covsim/assets)
install(TARGETS covsim EXPORT covsimTargets RUNTIME DESTINATION bin)
install(TARGETS covsim_core covsim_world covsim_render covsim_io covsim_app covsim_warnings
  EXPORT covsimTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY src/ DESTINATION include/covsim FILES_MATCHING PATTERN "*.hpp")
install(DIRECTORY assets/ DESTINATION ${COVSIM_INSTALL_ASSETDIR})
install(EXPORT covsimTargets NAMESPACE covsim:: DESTINATION ${COVSIM_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/covsimConfig.cmake.in ${PROJECT_BINARY_DIR}/covsimConfig.cmake
  INSTALL_DESTINATION ${COVSIM_INSTALL_CMAKEDIR} PATH_VARS COVSIM_INSTALL_ASSETDIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/covsimConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/covsimConfig.cmake ${PROJECT_BINARY_DIR}/covsimConfigVersion.cmake
  DESTINATION ${COVSIM_INSTALL_CMAKEDIR})

# python: the covsim package (pybind11) and its install, COVSIM_PYTHON (src/python/).
add_subdirectory(src/python)

if(PROJECT_IS_TOP_LEVEL)
  include(CTest)
  if(BUILD_TESTING)
    add_subdirectory(tests)
  endif()
  find_package(benchmark REQUIRED)
  add_executable(covsim-bench bench/covsim_bench.cpp)
  target_link_libraries(covsim-bench PRIVATE covsim_app benchmark::benchmark covsim_warnings)
  target_compile_definitions(covsim-bench PRIVATE COVSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

if(COVSIM_FUZZ)
  add_executable(scene_fuzz tests/fuzz/scene_fuzz.cpp)
  target_link_libraries(scene_fuzz PRIVATE covsim_io covsim_warnings)
  target_link_options(scene_fuzz PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(scene_fuzz PRIVATE COVSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
