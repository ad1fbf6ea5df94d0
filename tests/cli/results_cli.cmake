# Results and ratings from hosted matches (issue #36): `kenka host --results` keeps each finished
# match in a SQLite store with its players' Glicko-2 ratings; `kenka ratings` and `kenka
# results` read them back. A store that cannot be opened when the match ends loses nothing: the
# result waits in the spool, and the next host that reaches a store writes it there.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK}/not-a-store.sqlite)  # a folder: SQLite cannot open it
set(ENV{XDG_STATE_HOME} ${WORK}/state)
function(host id store)
  execute_process(COMMAND ${KENKA} host --bots fighter,flier --slots 2 --id ${id} --seconds 2 --domain 228
                          --results ${store} --record ${WORK}/${id}.kenkarpl --json
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "kenka host --results ${store} (${rc}):\n${out}${err}")
  endif()
  set(host_out "${out}" PARENT_SCOPE)
endfunction()
# The store cannot be opened: the match is played, its result waits in the spool.
host(res-1 ${WORK}/not-a-store.sqlite)
if(NOT host_out MATCHES "\"event\":\"results\",\"written\":0,\"waiting\":1")
  message(FATAL_ERROR "the first result did not wait in the spool:\n${host_out}")
endif()
file(GLOB waiting ${WORK}/state/kenka/results-spool/*.json)
list(LENGTH waiting n)
if(NOT n EQUAL 1)
  message(FATAL_ERROR "the spool holds ${n} results, not 1")
endif()
# A store that opens: the waiting result goes in at the start, this match's at the end.
host(res-2 ${WORK}/results.sqlite)
if(NOT host_out MATCHES "\"event\":\"results_store\",\"store\":\"sqlite [^\"]*results.sqlite\",\"delivered\":1"
   OR NOT host_out MATCHES "\"event\":\"results\",\"store\"")
  message(FATAL_ERROR "the second host did not deliver the waiting result and its own:\n${host_out}")
endif()
file(GLOB waiting ${WORK}/state/kenka/results-spool/*.json)
if(waiting)
  message(FATAL_ERROR "the spool still holds ${waiting}")
endif()
execute_process(COMMAND ${KENKA} ratings --results ${WORK}/results.sqlite --json RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0 OR NOT out MATCHES "\"player\":\"bot:fighter\"" OR NOT out MATCHES "\"matches\":2")
  message(FATAL_ERROR "kenka ratings (${rc}):\n${out}")
endif()
execute_process(COMMAND ${KENKA} results --results ${WORK}/results.sqlite RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0 OR NOT out MATCHES "res-1/[0-9a-f]+  meadow" OR NOT out MATCHES "res-2/[0-9a-f]+  meadow"
   OR NOT out MATCHES "1\\. fighter 1")
  message(FATAL_ERROR "kenka results (${rc}):\n${out}")
endif()
# A replay by its match's id, as `kenka results` lists it.
string(REGEX MATCH "res-2/[0-9a-f]+" id2 "${out}")
execute_process(COMMAND ${KENKA} replay verify ${id2} --results ${WORK}/results.sqlite RESULT_VARIABLE rc OUTPUT_VARIABLE out
                ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "verified")
  message(FATAL_ERROR "kenka replay verify ${id2} (${rc}):\n${out}${err}")
endif()
execute_process(COMMAND ${KENKA} results --results ${WORK}/results.sqlite --player nobody RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0 OR NOT out MATCHES "no matches")
  message(FATAL_ERROR "kenka results --player nobody (${rc}):\n${out}")
endif()
include(${CMAKE_CURRENT_LIST_DIR}/usage_error.cmake)
expect_usage_error(results "--since wants a date, YYYY-MM-DD, not '2026-13'" --since 2026-13 --results ${WORK}/results.sqlite)
expect_usage_error(ratings "--top must be 1 to 100000" --top 0 --results ${WORK}/results.sqlite)
# What is not a store is said, exit 1.
file(WRITE ${WORK}/junk.sqlite "not a database, not at all; not a database, not at all; not a database")
execute_process(COMMAND ${KENKA} ratings --results ${WORK}/junk.sqlite RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT err MATCHES "the results store .*junk.sqlite")
  message(FATAL_ERROR "kenka ratings on a file that is no store (${rc}): ${err}")
endif()
# A replay name that is neither a file nor a kept match: the reader refuses it, and no store is
# made on the way (a mistyped name must not leave an empty store in the user's data folder).
execute_process(COMMAND ${CMAKE_COMMAND} -E env XDG_DATA_HOME=${WORK}/data ${KENKA} replay info nowhere/0123456789abcdef
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR EXISTS ${WORK}/data/kenka/results.sqlite)
  message(FATAL_ERROR "kenka replay info of a name that is nothing (${rc}): ${err}")
endif()
