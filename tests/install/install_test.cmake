# The install, end to end: `cmake --install` of the build into a fresh prefix, then a program
# built against it with find_package(covsim) and the installed bin/covsim, both run without
# COVSIM_ASSET_PATH so that they must find the installed assets.
#   cmake -DBUILD_DIR=<covsim build> -DSOURCE_DIR=<covsim source> -DWORK=<scratch folder>
#         -DSCENE=<scene.yaml> [-DGENERATOR=...] [-DCXX_COMPILER=...] [-DBUILD_TYPE=...]
#         -P install_test.cmake
foreach(var BUILD_DIR SOURCE_DIR WORK SCENE)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "install_test.cmake: -D${var}=... is required")
  endif()
endforeach()
if(NOT DEFINED BUILD_TYPE OR BUILD_TYPE STREQUAL "")
  set(BUILD_TYPE Release)
endif()

# Nothing may lead the programs to the source or build tree's assets.
unset(ENV{COVSIM_ASSET_PATH})
unset(ENV{CMAKE_PREFIX_PATH})
unset(ENV{covsim_DIR})

set(prefix "${WORK}/prefix")
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")

# Runs a command; stops the test with its output if it fails. Its stdout is left in `out`.
function(step name)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e
    WORKING_DIRECTORY "${WORK}")
  if(NOT rc STREQUAL "0")
    message(FATAL_ERROR "install: ${name} failed (exit ${rc})\ncommand: ${ARGN}\nstdout:\n${o}\nstderr:\n${e}")
  endif()
  set(out "${o}" PARENT_SCOPE)
  message(STATUS "install: ${name}: ok")
endfunction()

function(expect_file path)
  if(NOT EXISTS "${path}")
    message(FATAL_ERROR "install: missing ${path}")
  endif()
endfunction()

step("cmake --install" "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${prefix}" --config "${BUILD_TYPE}")

# The layout.
expect_file("${prefix}/bin/covsim")
foreach(h core/geometry.hpp core/team.hpp world/world.hpp render/renderer.hpp io/scene.hpp io/assets.hpp
          app/run.hpp app/simulation.hpp)
  expect_file("${prefix}/include/covsim/${h}")
endforeach()
expect_file("${prefix}/share/covsim/assets/robot.obj")
expect_file("${prefix}/share/covsim/assets/cylinder.obj")
file(GLOB_RECURSE config "${prefix}/*/covsimConfig.cmake")
file(GLOB_RECURSE config_version "${prefix}/*/covsimConfigVersion.cmake")
if(NOT config OR NOT config_version)
  message(FATAL_ERROR "install: no covsimConfig.cmake / covsimConfigVersion.cmake under ${prefix}")
endif()
foreach(layer core world render io app)
  file(GLOB_RECURSE lib "${prefix}/*/libcovsim_${layer}.a")
  if(NOT lib)
    message(FATAL_ERROR "install: no libcovsim_${layer}.a under ${prefix}")
  endif()
endforeach()

# A program built against the install: find_package(covsim), covsim::app.
set(generator_args)
if(DEFINED GENERATOR AND NOT GENERATOR STREQUAL "")
  list(APPEND generator_args -G "${GENERATOR}")
endif()
if(DEFINED CXX_COMPILER AND NOT CXX_COMPILER STREQUAL "")
  list(APPEND generator_args "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}")
endif()
step("configure the consumer" "${CMAKE_COMMAND}" -S "${SOURCE_DIR}/tests/install/consumer" -B "${WORK}/consumer"
  ${generator_args} "-DCMAKE_BUILD_TYPE=${BUILD_TYPE}" "-DCMAKE_PREFIX_PATH=${prefix}"
  -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
if(NOT out MATCHES "covsim [0-9.]+ from ${prefix}/")
  message(FATAL_ERROR "install: the consumer did not find covsim in ${prefix}:\n${out}")
endif()
step("build the consumer" "${CMAKE_COMMAND}" --build "${WORK}/consumer" --config "${BUILD_TYPE}" -j 2)

file(GLOB_RECURSE consumer "${WORK}/consumer/covsim_consumer")
list(GET consumer 0 consumer)
step("run the consumer" "${consumer}" "${SCENE}" "${WORK}/consumer-run")
message(STATUS "${out}")
if(NOT out MATCHES "robots: [1-9]")
  message(FATAL_ERROR "install: the consumer printed no robots:\n${out}")
endif()
if(NOT out MATCHES "robot mesh: ${prefix}/share/covsim/assets/robot.obj")
  message(FATAL_ERROR "install: the consumer's robot mesh is not the installed one:\n${out}")
endif()
expect_file("${WORK}/consumer-run/summary.json")
expect_file("${WORK}/consumer-run/timeseries.csv")

# The installed binary, from its own prefix.
step("installed covsim run" "${prefix}/bin/covsim" run "${SCENE}" --duration 0.1 --no-render --quiet
  --out "${WORK}/run")
expect_file("${WORK}/run/summary.json")
# The resolved scene names its meshes by asset name, not by the install's folder...
file(READ "${WORK}/run/scene.yaml" resolved)
if(NOT resolved MATCHES "robot\\.obj" OR resolved MATCHES "share/covsim/assets")
  message(FATAL_ERROR "install: run/scene.yaml does not name its meshes by asset name:\n${resolved}")
endif()
# ... and reads back with the installed binary to the same run.
step("installed covsim run of the resolved scene" "${prefix}/bin/covsim" run "${WORK}/run/scene.yaml"
  --no-render --quiet --out "${WORK}/rerun")
file(READ "${WORK}/run/timeseries.csv" first)
file(READ "${WORK}/rerun/timeseries.csv" second)
if(NOT first STREQUAL second)
  message(FATAL_ERROR "install: the run of run/scene.yaml differs from the first run (timeseries.csv)")
endif()
message(STATUS "install: all checks passed")
