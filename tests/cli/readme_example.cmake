# The README shows what `kenka fly` prints with no options; this keeps the two the same.
execute_process(COMMAND ${KENKA} fly RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "kenka fly failed: ${rc}")
endif()
file(READ ${README} readme)
string(REGEX REPLACE "\n$" "" out "${out}")
string(REPLACE "\n" "\n    " indented "    ${out}")
string(FIND "${readme}" "${indented}" pos)
if(pos EQUAL -1)
  message(FATAL_ERROR "README.md does not show what `kenka fly` prints now; it prints:\n${indented}\n"
                      "(update the block under 'prints how it flew:' and docs/fly-rectangle.svg)")
endif()
