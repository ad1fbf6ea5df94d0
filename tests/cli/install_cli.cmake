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
