# `kenka kite from-image` (issue #35): a shipped drawing becomes a design and its texture, both
# written, and `kenka fly` flies it; bad arguments and pictures that are not pictures exit 2
# with one line and write nothing.
include(${CMAKE_CURRENT_LIST_DIR}/usage_error.cmake)

file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(drawings ${ASSETS}/kites/drawings)

execute_process(COMMAND ${KENKA} kite from-image ${drawings}/wanwan.png --height 1.5 --out ${WORK}/mine.kite --json
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "from-image failed (${rc}):\n${out}${err}")
endif()
foreach(part "\"sail_from\":\"the alpha channel\"" "\"symmetric\":true" "\"height_m\":1.5")
  string(FIND "${out}" "${part}" pos)
  if(pos EQUAL -1)
    message(FATAL_ERROR "from-image --json lacks ${part}:\n${out}")
  endif()
endforeach()
if(NOT EXISTS ${WORK}/mine.kite OR NOT EXISTS ${WORK}/mine.png)
  message(FATAL_ERROR "from-image did not write mine.kite and mine.png")
endif()
file(READ ${WORK}/mine.kite design)
if(NOT design MATCHES "\ntexture mine.png\n" OR NOT design MATCHES "\nname mine\n")
  message(FATAL_ERROR "the design names no texture or another name:\n${design}")
endif()
execute_process(COMMAND ${KENKA} fly --kite ${WORK}/mine.kite --seconds 5 --json RESULT_VARIABLE rc OUTPUT_VARIABLE out
                ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "\"down\":")
  message(FATAL_ERROR "kenka fly on the new design failed (${rc}):\n${out}${err}")
endif()

set(never ${WORK}/never.kite)
expect_usage_error(kite "--out FILE is required" from-image ${drawings}/star.png)
expect_usage_error(kite "which picture?" from-image --out ${never})
expect_usage_error(kite "--spars must be auto, cross or none" from-image ${drawings}/star.png --out ${never} --spars diagonal)
expect_usage_error(kite "--tails must be 0 to 16" from-image ${drawings}/star.png --out ${never} --tails 99)
expect_usage_error(kite "--height must be" from-image ${drawings}/star.png --out ${never} --height 0)
expect_usage_error(kite "not a PNG or JPEG picture" from-image ${WORK}/mine.kite --out ${never})
expect_usage_error(kite "/dev/zero: not a regular file" from-image /dev/zero --out ${never})
expect_usage_error(kite "cannot open the picture" from-image ${WORK}/nothing.png --out ${never})
expect_usage_error(kite "unknown action 'draw'" draw)
if(EXISTS ${never} OR EXISTS ${WORK}/never.png)
  message(FATAL_ERROR "a refused picture left a file behind")
endif()

# `kenka kite tune`: a design that flies is tuned and written with its texture beside it; one
# too heavy to fly anywhere says so, shows the nearest miss, exits 1 and writes nothing.
file(MAKE_DIRECTORY ${WORK}/tuned)
execute_process(COMMAND ${KENKA} kite tune ${WORK}/mine.kite --wind 6 --seconds 10 --out ${WORK}/tuned/mine.kite --json
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "\"flies\":true" OR NOT out MATCHES "\"flight\":\"settles\"")
  message(FATAL_ERROR "tune of the wanwan failed (${rc}):\n${out}${err}")
endif()
if(NOT EXISTS ${WORK}/tuned/mine.kite OR NOT EXISTS ${WORK}/tuned/mine.png)
  message(FATAL_ERROR "tune did not write the design and its texture into tuned/")
endif()
file(READ ${WORK}/mine.kite design)
string(REPLACE "sail_density 0.0400" "sail_density 9" heavy "${design}")
file(WRITE ${WORK}/heavy.kite "${heavy}")
execute_process(COMMAND ${KENKA} kite tune ${WORK}/heavy.kite --wind 4..6 --seconds 5 --no-tails RESULT_VARIABLE rc
                OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT out MATCHES "flies nowhere in 4.0..6.0 m/s: nothing written" OR NOT out MATCHES "the nearest miss")
  message(FATAL_ERROR "tune of a kite too heavy to fly: expected exit 1 and the nearest miss (${rc}):\n${out}${err}")
endif()
if(EXISTS ${WORK}/heavy-tuned.kite)
  message(FATAL_ERROR "a tune that found no flight wrote a design")
endif()
expect_usage_error(kite "--wind must lie within 1..30 m/s" tune ${WORK}/mine.kite --wind 9..3)
expect_usage_error(kite "--wind must be LO..HI or one speed" tune ${WORK}/mine.kite --wind fast)
expect_usage_error(kite "which design?" tune --wind 6)
expect_usage_error(kite "cannot open file" tune ${WORK}/none.kite)

# The design travels with the match (issue #35): a match flown with the new design, recorded,
# verifies and renders from an asset folder that does not have it, after the design's own file
# has changed.
file(MAKE_DIRECTORY ${WORK}/assets/kites ${WORK}/bare/kites)
file(COPY ${ASSETS}/aero ${ASSETS}/arenas DESTINATION ${WORK}/assets)
file(COPY ${ASSETS}/aero ${ASSETS}/arenas ${ASSETS}/kites/rectangle.kite DESTINATION ${WORK}/bare)
file(RENAME ${WORK}/bare/rectangle.kite ${WORK}/bare/kites/rectangle.kite)
file(COPY ${WORK}/mine.kite ${WORK}/mine.png ${ASSETS}/kites/rectangle.kite DESTINATION ${WORK}/assets/kites)
execute_process(COMMAND ${KENKA} match --assets ${WORK}/assets --kites mine,rectangle --bots flier,flier --seconds 3
                --record ${WORK}/carried.kenkarpl RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "a match with the drawn design failed (${rc}): ${err}")
endif()
file(WRITE ${WORK}/assets/kites/mine.kite "name changed\n")
execute_process(COMMAND ${KENKA} replay verify ${WORK}/carried.kenkarpl --assets ${WORK}/bare RESULT_VARIABLE rc
                OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "^verified")
  message(FATAL_ERROR "the replay did not verify without its design's file (${rc}):\n${out}${err}")
endif()
# (Mesa keeps allocations to the end of the process: not ours to leak-check under ASan.)
execute_process(COMMAND ${CMAKE_COMMAND} -E env MESA_SHADER_CACHE_DISABLE=true ASAN_OPTIONS=detect_leaks=0
                ${KENKA} replay render ${WORK}/carried.kenkarpl --assets ${WORK}/bare --out ${WORK}/carried.avi
                --to 0.5 --size 320x180 RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT EXISTS ${WORK}/carried.avi)
  message(FATAL_ERROR "the replay did not render without its design's file (${rc}):\n${err}")
endif()

# A host announces only kites a match allows (issue #35). The rectangle at 2 kg/m^2: its
# 0.96 m^2 sail 1.92 kg, its three bamboo spars 0.087 kg, its two tails 0.005 kg: 2.01 kg.
file(READ ${WORK}/assets/kites/rectangle.kite rect)
string(REPLACE "sail_density 0.11" "sail_density 2" heavy_rect "${rect}")
file(WRITE ${WORK}/assets/kites/lead.kite "${heavy_rect}")
expect_usage_error(host "--kites: lead: 2.01 kg with its spars and tails; a match allows at most 1 kg" --assets
  ${WORK}/assets --kites lead --slots 2)
