# The commands' --json output is JSON a parser reads, whatever the names hold: a kite named with
# quotes and a backslash (a design's name is any one word) is escaped, not printed raw. Before
# nlohmann-json wrote it, `kenka fly --json` printed such a name as it was: invalid JSON.
# Usage: cmake -DKENKA=<kenka> -DSOURCE=<assets/kites/rectangle.kite> -DWORK=<dir> -P json_cli.cmake
file(MAKE_DIRECTORY ${WORK})
file(READ ${SOURCE} design)
string(REPLACE "name rectangle" "name say\"hi\"\\back" design "${design}")
file(WRITE ${WORK}/quoted.kite "${design}")
execute_process(COMMAND ${KENKA} fly --kite ${WORK}/quoted.kite --seconds 1 --json RESULT_VARIABLE rc
                OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "kenka fly --json failed (${rc}): ${err}")
endif()
string(JSON kite ERROR_VARIABLE bad GET "${out}" kite)
if(bad)
  message(FATAL_ERROR "kenka fly --json is not JSON (${bad}):\n${out}")
endif()
if(NOT kite STREQUAL "say\"hi\"\\back")
  message(FATAL_ERROR "the kite's name came back as '${kite}'")
endif()
string(JSON hash GET "${out}" state_hash)
string(JSON ticks GET "${out}" ticks)
if(NOT hash MATCHES "^[0-9a-f]+$" OR NOT ticks EQUAL 120)
  message(FATAL_ERROR "state_hash '${hash}', ticks '${ticks}':\n${out}")
endif()
