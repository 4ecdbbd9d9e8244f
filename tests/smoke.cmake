# One shipped scene, a short run through the covsim binary, then its outputs file by file:
#   cmake -DCOVSIM=<covsim> -DSCENE=<scene.yaml> -DOUT=<folder> [-DWORLD=bullet|kinematic]
#         [-DDURATION=<s>, at least 1.1: the heatmap at 1 s is checked] -P smoke.cmake
foreach(var COVSIM SCENE OUT)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "smoke.cmake: -D${var}=... is required")
  endif()
endforeach()

file(REMOVE_RECURSE "${OUT}")
if(NOT DEFINED WORLD OR WORLD STREQUAL "")
  set(WORLD bullet)
endif()
if(NOT DEFINED DURATION OR DURATION STREQUAL "")
  set(DURATION 3)
endif()
execute_process(
  COMMAND "${COVSIM}" run "${SCENE}" --out "${OUT}" --duration ${DURATION} --quiet
          --set "outputs.heatmap_times=[1]" --set "world=${WORLD}"
  RESULT_VARIABLE rc
  OUTPUT_VARIABLE out
  ERROR_VARIABLE err)
if(NOT rc STREQUAL "0")
  message(FATAL_ERROR "smoke: covsim run ${SCENE} failed (exit ${rc})\nstdout:\n${out}\nstderr:\n${err}")
endif()

# What the scene asks for, from the resolved scene.yaml that the run wrote: a swarm scene
# turns the robot cameras and the per-robot pictures off.
file(READ "${OUT}/scene.yaml" resolved)
set(expected scene.yaml timeseries.csv global.csv summary.json events.csv contacts.csv modes.csv
    video/overview.mp4 heatmap_final.png heatmap_t0001.png)
if(NOT resolved MATCHES "\n  robots: false\n")
  list(APPEND expected video/robots.mp4)
endif()
if(NOT resolved MATCHES "\n  robot_heatmaps: false\n")
  list(APPEND expected robot_0_final.png)
endif()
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
foreach(key real_time_factor phase_wall_s)
  string(FIND "${summary}" "\"${key}\"" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "smoke: ${SCENE}: ${OUT}/summary.json has no \"${key}\"")
  endif()
endforeach()
message(STATUS "smoke: ${SCENE}: all ${OUT} outputs present")
