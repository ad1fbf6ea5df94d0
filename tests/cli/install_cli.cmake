# kenka installed like any Debian program (issue #36): `cmake --install` into a prefix of its
# own puts the program in bin/ and its assets in share/kenka/assets/, and the installed program,
# with no KENKA_ASSETS and the build tree out of its sight, finds them beside itself, says its
# versions, and flies a kite. The licence goes with it.
file(REMOVE_RECURSE ${WORK})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD} --prefix ${WORK}/prefix RESULT_VARIABLE rc
                OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install (${rc}): ${err}")
endif()
foreach(f bin/kenka share/kenka/assets/aero/flat_kite.aero share/kenka/assets/kites/rectangle.kite
          share/kenka/assets/arenas/meadow.arena share/doc/kenka/LICENSE)
  if(NOT EXISTS ${WORK}/prefix/${f})
    message(FATAL_ERROR "cmake --install did not put ${f} under the prefix")
  endif()
endforeach()
execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=KENKA_ASSETS ${WORK}/prefix/bin/kenka --version
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "^kenka [0-9]+\\.[0-9]+\\.[0-9]+ \\(build kenka-"
   OR NOT out MATCHES "protocol [0-9]+, replay format [0-9]+"
   OR NOT out MATCHES "assets ${WORK}/prefix/share/kenka/assets")
  message(FATAL_ERROR "the installed kenka --version (${rc}):\n${out}${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=KENKA_ASSETS ${WORK}/prefix/bin/kenka fly --seconds 2 --json
                WORKING_DIRECTORY ${WORK} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "\"kite\"")
  message(FATAL_ERROR "the installed kenka fly (${rc}):\n${out}${err}")
endif()
# The systemd unit goes with it, and systemd's own checker takes it (where systemd-analyze is
# there), its ExecStart pointed at the installed program.
if(NOT EXISTS ${WORK}/prefix/lib/systemd/system/kenka-serve.service)
  message(FATAL_ERROR "cmake --install did not put the systemd unit in lib/systemd/system")
endif()
find_program(SYSTEMD_ANALYZE systemd-analyze)
if(SYSTEMD_ANALYZE)
  file(READ ${WORK}/prefix/lib/systemd/system/kenka-serve.service unit)
  string(REPLACE "/usr/local/bin/kenka" "${WORK}/prefix/bin/kenka" unit "${unit}")
  file(WRITE ${WORK}/unit/kenka-serve.service "${unit}")
  execute_process(COMMAND ${SYSTEMD_ANALYZE} verify ${WORK}/unit/kenka-serve.service RESULT_VARIABLE rc
                  OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR NOT "${out}${err}" STREQUAL "")
    message(FATAL_ERROR "systemd-analyze verify kenka-serve.service (${rc}):\n${out}${err}")
  endif()
else()
  message(STATUS "systemd-analyze is not installed: the unit's syntax is not checked")
endif()
