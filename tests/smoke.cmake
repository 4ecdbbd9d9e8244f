# One shipped scene, a short run through the covsim binary, then its outputs file by file:
#   cmake -DCOVSIM=<covsim> -DSCENE=<scene.yaml> -DOUT=<folder> [-DWORLD=bullet|kinematic] -P smoke.cmake
foreach(var COVSIM SCENE OUT)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "smoke.cmake: -D${var}=... is required")
  endif()
endforeach()

file(REMOVE_RECURSE "${OUT}")
if(NOT DEFINED WORLD OR WORLD STREQUAL "")
  set(WORLD bullet)
endif()
execute_process(
  COMMAND "${COVSIM}" run "${SCENE}" --out "${OUT}" --duration 3 --quiet
          --set "outputs.heatmap_times=[1]" --set "world=${WORLD}"
  RESULT_VARIABLE rc
  OUTPUT_VARIABLE out
  ERROR_VARIABLE err)
if(NOT rc STREQUAL "0")
  message(FATAL_ERROR "smoke: covsim run ${SCENE} failed (exit ${rc})\nstdout:\n${out}\nstderr:\n${err}")
endif()

set(expected scene.yaml timeseries.csv global.csv summary.json events.csv contacts.csv modes.csv
    video/overview.mp4 video/robots.mp4
    heatmap_final.png heatmap_t0001.png robot_0_final.png)
find_program(GNUPLOT gnuplot)
if(GNUPLOT)
  list(APPEND expected plot_error.png plot_distances.png plot_paths.png)
else()
  message(STATUS "smoke: gnuplot not found: plots not checked")
endif()

foreach(f IN LISTS expected)
  if(NOT EXISTS "${OUT}/${f}")
    message(FATAL_ERROR "smoke: ${SCENE}: missing output ${OUT}/${f}")
  endif()
  file(SIZE "${OUT}/${f}" size)
  if(size EQUAL 0)
    message(FATAL_ERROR "smoke: ${SCENE}: empty output ${OUT}/${f}")
  endif()
endforeach()

file(READ "${OUT}/summary.json" summary)
string(FIND "${summary}" "\"real_time_factor\"" at)
if(at EQUAL -1)
  message(FATAL_ERROR "smoke: ${SCENE}: ${OUT}/summary.json has no \"real_time_factor\"")
endif()
message(STATUS "smoke: ${SCENE}: all ${OUT} outputs present")
