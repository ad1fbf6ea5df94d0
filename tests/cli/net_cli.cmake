# kenka host, join and bot as a user runs them: help that explains, one-line errors for bad
# arguments (exit 2), and a clear failure when there is no match to join (exit 1).
foreach(cmd host join bot)
  execute_process(COMMAND ${KENKA} ${cmd} --help RESULT_VARIABLE rc OUTPUT_VARIABLE out)
  if(NOT rc EQUAL 0 OR NOT out MATCHES "usage: kenka ${cmd}" OR NOT out MATCHES "--domain")
    message(FATAL_ERROR "kenka ${cmd} --help (${rc}):\n${out}")
  endif()
endforeach()
include(${CMAKE_CURRENT_LIST_DIR}/usage_error.cmake)
expect_usage_error(host "--snapshot 7 must divide the tick rate 120" --snapshot 7)
expect_usage_error(host "--bots: names 3 bots for 2 slots" --bots flier,flier,flier --slots 2)
expect_usage_error(host "--start-when-full and --start-after: choose one" --start-when-full --start-after 3)
expect_usage_error(host "--domain must be 0 to 230" --domain 231)
expect_usage_error(host "unknown bot 'pilot'" --bots pilot)
expect_usage_error(host "--id is at most 32 characters" --id aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa)
expect_usage_error(host "--pace: on or off, not 'sometimes'" --pace sometimes)
expect_usage_error(host "--budget 64 kbit/s leaves 6 bytes for each of a player's snapshots at 120 Hz; it needs"
  --budget 64 --snapshot 120 --bots flier --id t --domain 229)
expect_usage_error(join "--device: unknown device 'wiimote'" --device wiimote)
expect_usage_error(join "--rejoin wants the match's id" --rejoin 3:1234)
expect_usage_error(join "--host-key wants a key's fingerprint" --host-key 1234)
expect_usage_error(spectate "--host-key wants a key's fingerprint" --host-key zz --http 127.0.0.1:0)
expect_usage_error(host "--id: letters, digits, '.', '_' and '-' only" --id "a/b")
expect_usage_error(host "--spectators must be" --spectators 1000)
# A rejoin with nothing kept for it: said plainly, naming the file, exit 1.
execute_process(COMMAND ${CMAKE_COMMAND} -E env XDG_STATE_HOME=${WORK_DIR}/no-state ${KENKA} join --rejoin nomatch --domain 229
  RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT err MATCHES "nothing to rejoin match nomatch with: .*/kenka/rejoin-nomatch.json is missing")
  message(FATAL_ERROR "kenka join --rejoin with no file (${rc}): ${err}")
endif()
expect_usage_error(join "--view wants HOST:PORT" --view nowhere)
expect_usage_error(join "--view wants HOST:PORT" --view 127.0.0.1:70000)
expect_usage_error(join "--no-view and --view or --view-size: one or the other" --no-view --view 127.0.0.1:8090)
expect_usage_error(join "--view-size must be even" --view-size 961x540)
expect_usage_error(bot "--kind: unknown bot 'pilot'" --kind pilot)
# Nothing to join: said plainly, exit 1 (domain 229 has no host in the tests).
execute_process(COMMAND ${KENKA} bot --domain 229 --timeout 1 RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT err MATCHES "no match announced on domain 229 within 1 s")
  message(FATAL_ERROR "kenka bot with no host (${rc}): ${err}")
endif()
expect_usage_error(join "--force-preset: unknown preset 'giant'" --force-preset giant)
expect_usage_error(join "--force-scale must be 0 to 0.1" --force-scale 2)
expect_usage_error(join "--force-preset and --force-scale: one or the other" --force-preset child --force-scale 0.01)
expect_usage_error(join "--legs: auto or still" --legs run)
expect_usage_error(bot "--device: a bot plays through sim only" --device phantom)
# A PHANTOM without OpenHaptics: said before any match is looked for, with what to do (exit 1).
execute_process(COMMAND ${CMAKE_COMMAND} -E env KENKA_HD_LIBRARY=/nonexistent/libHD.so ${KENKA} join --device phantom --domain 229
  RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT err MATCHES "--device phantom: the OpenHaptics HD library could not be loaded"
   OR NOT err MATCHES "/nonexistent/libHD.so" OR NOT err MATCHES "--device sim")
  message(FATAL_ERROR "kenka join --device phantom without the library (${rc}): ${err}")
endif()
execute_process(COMMAND ${KENKA} join --device gamepad --gamepad /nonexistent/js7 --domain 229
  RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT err MATCHES "cannot read the gamepad /nonexistent/js7")
  message(FATAL_ERROR "kenka join --device gamepad without a pad (${rc}): ${err}")
endif()
# The keyboard without a terminal (ctest's standard input is none): refused before any slot is
# taken, where it used to take one and play the match with no input at all.
execute_process(COMMAND ${KENKA} join --device keyboard --domain 229 INPUT_FILE /dev/null
  RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT err MATCHES "--device keyboard: standard input is not a terminal")
  message(FATAL_ERROR "kenka join --device keyboard without a terminal (${rc}): ${err}")
endif()
# The library there but no device answering: the HD error text.
execute_process(COMMAND ${CMAKE_COMMAND} -E env FAKE_HD_FAIL=hdInitDevice ${KENKA} join --device phantom
  --hd-library ${FAKE_HD} --domain 229 RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT err MATCHES "no PHANTOM answered" OR NOT err MATCHES "Communication error")
  message(FATAL_ERROR "kenka join --device phantom with no device (${rc}): ${err}")
endif()
# kenka serve and kenka list (issue #36): help, bad arguments, and a bad rotation entry named by
# its file and line before anything starts.
foreach(cmd serve list)
  execute_process(COMMAND ${KENKA} ${cmd} --help RESULT_VARIABLE rc OUTPUT_VARIABLE out)
  if(NOT rc EQUAL 0 OR NOT out MATCHES "usage: kenka ${cmd}" OR NOT out MATCHES "--domain")
    message(FATAL_ERROR "kenka ${cmd} --help (${rc}):\n${out}")
  endif()
endforeach()
expect_usage_error(serve "--matches must be 1 to 64" --matches 0)
expect_usage_error(serve "--drain-timeout must be 0 to 86400 s" --drain-timeout -1)
expect_usage_error(serve "a rotation file" --rotation /dev/zero)
file(WRITE ${WORK_DIR}/bad-rotation.txt "[duel]\nslots 2\n\n[big]\nslots 2\nwind 99\n")
expect_usage_error(serve "bad-rotation.txt:6: wind: must be 0 to 30 m/s, got 99 (in [big])"
  --rotation ${WORK_DIR}/bad-rotation.txt)
expect_usage_error(serve "--metrics nowhere: wants HOST:PORT" --metrics nowhere --domain 229)
expect_usage_error(list "--wait must be 0 to 600 s" --wait 1000)
expect_usage_error(host "--label: letters, digits, '-' and '_' only" --label "a b")
expect_usage_error(join "--any and --match: choose one" --any --match m)
expect_usage_error(bot "--label chooses among matches with --any" --label duel)
# --any with nothing to join: said plainly, exit 1.
execute_process(COMMAND ${KENKA} bot --any --label ranked --domain 229 --timeout 1 RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT err MATCHES "no match with a free slot labelled ranked on domain 229 within 1 s")
  message(FATAL_ERROR "kenka bot --any with no host (${rc}): ${err}")
endif()
