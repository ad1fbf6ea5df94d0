# kenka match --record and kenka replay as a user runs them: a recording, its info, verify and
# seek, and one-line errors naming the byte offset of a cut file.
set(file ${WORK}/replay_cli.kenkarpl)
file(REMOVE ${file} ${file}.part)
execute_process(COMMAND ${KENKA} match --arena pocket --line 20 --seconds 4 --record ${file} RESULT_VARIABLE rc
                OUTPUT_VARIABLE played ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT EXISTS ${file} OR EXISTS ${file}.part)
  message(FATAL_ERROR "kenka match --record failed (${rc}): ${err}")
endif()
execute_process(COMMAND ${KENKA} replay info ${file} RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0 OR NOT out MATCHES "480 ticks \\(4.00 s\\)" OR NOT out MATCHES "arena pocket")
  message(FATAL_ERROR "kenka replay info (${rc}):\n${out}")
endif()
# Its events and result (issue #36), from the match played again: the same end, contacts and
# final state as the match itself printed.
string(REGEX MATCH "state hash ([0-9a-f]+)" _ "${played}")
set(hash ${CMAKE_MATCH_1})
string(REGEX MATCHALL "contact " contacts "${played}")
list(LENGTH contacts n_contacts)
if(NOT out MATCHES "events +\\(the match played again" OR NOT out MATCHES "0.00 s  start"
   OR NOT out MATCHES "3.99 s  end" OR NOT out MATCHES "result +the match's end after 4.00 s, state hash 0*${hash}"
   OR NOT out MATCHES "contacts +${n_contacts} between lines" OR NOT out MATCHES "1\\. fighter 1")
  message(FATAL_ERROR "kenka replay info's events and result, against the match's own (${hash}, ${n_contacts} contacts):\n${out}")
endif()
execute_process(COMMAND ${KENKA} replay info ${file} --structure RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0 OR out MATCHES "events" OR NOT out MATCHES "arena pocket")
  message(FATAL_ERROR "kenka replay info --structure (${rc}):\n${out}")
endif()
execute_process(COMMAND ${KENKA} replay verify ${file} RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0 OR NOT out MATCHES "verified: 480 ticks replayed")
  message(FATAL_ERROR "kenka replay verify (${rc}):\n${out}")
endif()
execute_process(COMMAND ${KENKA} replay seek ${file} --tick 240 --json RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0 OR NOT out MATCHES "\"tick\":240" OR NOT out MATCHES "matches the recording")
  message(FATAL_ERROR "kenka replay seek (${rc}):\n${out}")
endif()

# A cut file: exit 2, one line, the offset named.
file(SIZE ${file} size)
math(EXPR keep "${size} - 25")  # inside the last inputs chunk (the end mark is 20 bytes)
execute_process(COMMAND head -c ${keep} ${file} OUTPUT_FILE ${file}.cut)
include(${CMAKE_CURRENT_LIST_DIR}/usage_error.cmake)
expect_usage_error(replay "the file is cut inside a chunk" verify ${file}.cut)
expect_usage_error(replay ": byte " info ${file}.cut)
expect_usage_error(replay "seek needs --tick N" seek ${file})
expect_usage_error(replay "unknown action 'play'" play ${file})
expect_usage_error(replay "not a kenka replay" info ${CMAKE_CURRENT_LIST_DIR}/replay_cli.cmake)
expect_usage_error(replay "is past the replay's end" seek ${file} --tick 100000)
# Rendering it (issue #7): a small video, the progress bar on stderr, its summary on stdout.
expect_usage_error(replay "render needs --out VIDEO" render ${file})
expect_usage_error(replay "a video's name ends in .mp4 (H.264) or .avi" render ${file} --out x.gif)
expect_usage_error(replay "--size wants WxH" render ${file} --out x.mp4 --size big)
expect_usage_error(replay "--camera: unknown camera 'drone'" render ${file} --out x.mp4 --camera drone)
expect_usage_error(replay "--fps must be 1 to 120" render ${file} --out x.mp4 --fps 0)
# A start past the end (issue #34: --from 1e20 wrapped to a tick and rendered it all before).
expect_usage_error(replay "nothing to render: --from 1e+20 s is at or past the replay's end (4.00 s)" render ${file}
  --out ${WORK}/never.avi --from 1e20)
# (Mesa keeps allocations to the end of the process: not ours to leak-check under ASan.)
execute_process(COMMAND ${CMAKE_COMMAND} -E env MESA_SHADER_CACHE_DISABLE=true ASAN_OPTIONS=detect_leaks=0
  ${KENKA} replay render ${file} --out ${WORK}/replay-cli.avi --size 160x90 --fps 10 --camera eye:1
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "wrote .*replay-cli.avi: 41 frames, 160x90 at 10 fps, MJPG"
   OR NOT err MATCHES "100%  frame 41 of 41" OR NOT EXISTS ${WORK}/replay-cli.avi)
  message(FATAL_ERROR "kenka replay render (${rc}):\n${out}\n${err}")
endif()
file(REMOVE ${file} ${file}.cut ${WORK}/replay-cli.avi)
