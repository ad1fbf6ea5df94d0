# kenka wind as a user runs it: the report, the pictures, and one-line errors.
execute_process(COMMAND ${KENKA} wind --arena town --seconds 2 --json RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "kenka wind failed (${rc}): ${err}")
endif()
foreach(field "\"arena\":\"town\"" "\"grid\":\\[60,32,16\\]" "\"step_ms_mean\":" "\"step_ms_p95\":"
              "\"divergence_max\":[0-9.e+-]+" "\"speed_at_height_m_s\":{\"2\":")
  if(NOT out MATCHES "${field}")
    message(FATAL_ERROR "kenka wind --json lacks ${field}:\n${out}")
  endif()
endforeach()
# The worst divergence of the run, a number (a missing field or null fails) below 1e-3.
string(JSON worst ERROR_VARIABLE missing GET "${out}" divergence_max_over_run)
if(missing OR NOT worst MATCHES "^[0-9.e+-]+$" OR NOT worst LESS 1e-3)
  message(FATAL_ERROR "divergence '${worst}' is not below 1e-3 ${missing}")
endif()

set(prefix ${CMAKE_CURRENT_BINARY_DIR}/wind_picture)
file(REMOVE ${prefix}-plan.png ${prefix}-section.png)
execute_process(COMMAND ${KENKA} wind --arena hill --seconds 1 --png ${prefix} RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "kenka wind --png failed: ${rc}")
endif()
foreach(view plan section)
  file(READ ${prefix}-${view}.png head LIMIT 8 HEX)
  if(NOT head STREQUAL "89504e470d0a1a0a")
    message(FATAL_ERROR "${prefix}-${view}.png is not a PNG (starts ${head})")
  endif()
endforeach()

include(${CMAKE_CURRENT_LIST_DIR}/usage_error.cmake)
expect_usage_error(wind "--arena is required")
expect_usage_error(wind "for this arena use 30x16x8" --arena town --grid 30x30x30)
expect_usage_error(wind "cannot open file" --arena /nonexistent.arena)
expect_usage_error(wind "--wind must be 0 to 60 m/s" --arena town --wind 100)
expect_usage_error(wind "--kernels must be wide or plain" --arena town --kernels avx9)
expect_usage_error(wind "--threads must be 1 to 16" --arena town --threads 0)
expect_usage_error(wind "--advection must be semi-lagrangian or maccormack, got 'bfecc'" --arena town --advection bfecc)
expect_usage_error(wind "--solver must be multigrid, diagonal or jacobi" --arena town --solver sor)
expect_usage_error(wind "--trace must be euler or midpoint, got 'rk4'" --arena town --trace rk4)
expect_usage_error(wind "--tolerance must be 1e-6 to 0.1" --arena town --tolerance 0)
expect_usage_error(wind "--warm-start must be leftover or last, got 'cold'" --arena town --warm-start cold)

# A match's wind (30 Hz steps to 1e-3) from either start: both meet the stop on every step, and
# the start corrected for the leftover divergence iterates less (wind_projection.cpp).
foreach(start leftover last)
  execute_process(COMMAND ${KENKA} wind --arena meadow --seconds 10 --step 0.0333333333 --tolerance 1e-3
                          --warm-start ${start} --json RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(REGEX MATCH "\"cg_iterations_mean\":([0-9.]+)" m "${out}")
  set(its_${start} ${CMAKE_MATCH_1})
  string(JSON worst ERROR_VARIABLE missing GET "${out}" divergence_max_over_run)  # below 1e-3, as for town above
  if(NOT rc EQUAL 0 OR NOT out MATCHES "\"warm_start\":\"${start}\"" OR missing OR NOT worst MATCHES "^[0-9.e+-]+$"
     OR NOT worst LESS 1e-3)
    message(FATAL_ERROR "kenka wind --warm-start ${start} (${rc}): ${err}${out}")
  endif()
endforeach()
if(NOT its_leftover LESS its_last)
  message(FATAL_ERROR "the leftover start iterated ${its_leftover} times a step, the last pressure's ${its_last}")
endif()

# The valley: terrain from its height map, an orchard; MacCormack and the diagonal solver run too.
execute_process(COMMAND ${KENKA} wind --arena valley --seconds 1 --advection maccormack --solver diagonal --json
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "\"arena\":\"valley\"")
  message(FATAL_ERROR "kenka wind --arena valley failed (${rc}): ${err}${out}")
endif()

# The state hash of `kenka wind ARGS --json` into OUT_VAR.
function(wind_hash out_var)
  execute_process(COMMAND ${KENKA} wind ${ARGN} --json OUTPUT_VARIABLE out RESULT_VARIABLE rc)
  string(REGEX MATCH "\"state_hash\":\"([0-9a-f]+)\"" m "${out}")
  if(NOT rc EQUAL 0 OR CMAKE_MATCH_1 STREQUAL "")
    message(FATAL_ERROR "kenka wind ${ARGN} gave no hash (${rc}):\n${out}")
  endif()
  set(${out_var} ${CMAKE_MATCH_1} PARENT_SCOPE)
endfunction()

# The midpoint trace runs and gives another wind than the default Euler trace.
wind_hash(trace_euler --arena town --seconds 1 --trace euler)
wind_hash(trace_midpoint --arena town --seconds 1 --trace midpoint)
if(trace_euler STREQUAL trace_midpoint)
  message(FATAL_ERROR "--trace midpoint gave the Euler trace's wind (${trace_euler})")
endif()

# The same wind to the last bit with 1 and 2 threads (the state hash in the report).
wind_hash(hash_1 --arena riverbank --seconds 2 --threads 1)
wind_hash(hash_2 --arena riverbank --seconds 2 --threads 2)
if(NOT hash_1 STREQUAL hash_2)
  message(FATAL_ERROR "1 thread: ${hash_1}, 2 threads: ${hash_2}")
endif()

# The same wind to the last bit with the AVX2 kernels and the plain ones (where the CPU has
# AVX2; elsewhere both runs are plain).
wind_hash(hash_wide --arena town --seconds 3 --kernels wide)
wind_hash(hash_plain --arena town --seconds 3 --kernels plain)
if(NOT hash_wide STREQUAL hash_plain)
  message(FATAL_ERROR "wide kernels: ${hash_wide}, plain: ${hash_plain}")
endif()

# --turn: the paper's Fig. 11, the wind turning from along x to along y mid-run; the flow over
# the arena's centre follows (slowly: the interior adapts as the new wind sweeps across).
# The field must be there and a number: a missing field or a NaN (printed "nan", or "-nan") has
# no match, and an empty CMAKE_MATCH_1 would pass both comparisons.
execute_process(COMMAND ${KENKA} wind --arena riverbank --seconds 60 --turn 90@10 --gusts 0 --json OUTPUT_VARIABLE out RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR NOT out MATCHES "\"direction_at_10m_deg\":(-?[0-9]+(\\.[0-9]+)?)[,}]")
  message(FATAL_ERROR "kenka wind --turn (${rc}) reports no direction_at_10m_deg as a number:\n${out}")
endif()
set(direction ${CMAKE_MATCH_1})
if(direction LESS 45 OR direction GREATER 95)
  message(FATAL_ERROR "after turning toward 90 deg the wind at the centre points ${direction} deg:\n${out}")
endif()
expect_usage_error(wind "--turn wants DEG@SECONDS" --arena town --turn 90)
