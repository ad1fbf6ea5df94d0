# Hostile arguments and paths (issue #34), as an attacker or a slip of the hand gives them: each
# was a SIGFPE, a read until memory ran out, a silently ignored value or a device replaced by a
# regular file before. Each must now be a one-line error and exit 2, or, for a FIFO and "-",
# the output written where it was asked for.
# Usage: cmake -DKENKA=<kenka> -DWORK=<scratch folder> -P hostile_cli.cmake
include(${CMAKE_CURRENT_LIST_DIR}/usage_error.cmake)
file(MAKE_DIRECTORY ${WORK})

# Empty lists: `i % 0` (match_command.cpp, host_command.cpp) before.
expect_usage_error(match "--kites wants a comma-separated list with no empty item, got ''" --kites=)
expect_usage_error(match "--manja wants a comma-separated list with no empty item, got ''" --manja=)
expect_usage_error(match "--kites wants a comma-separated list with no empty item, got 'yakko,'" --kites yakko,)
expect_usage_error(host "--kites wants a comma-separated list with no empty item, got ''" --kites=)
expect_usage_error(host "--manja wants a comma-separated list with no empty item, got ''" --manja=)

# Inputs that are not files: read until memory ran out before.
expect_usage_error(fly "/dev/zero: a character device, not a kite file" --kite /dev/zero)
expect_usage_error(fly "/dev/urandom: a character device, not an arena file" --arena /dev/urandom)
expect_usage_error(replay "/dev/zero: a character device, not a replay" info /dev/zero)
expect_usage_error(replay "${WORK}: a folder, not a replay" verify ${WORK})
expect_usage_error(match "/dev/zero: a character device, not an arena file" --arena /dev/zero)

# Values out of range: ignored before.
expect_usage_error(fly "reel must be -5 to 5 m/s" --reel 1e308)
expect_usage_error(fly "direction must be -360 to 360 degrees" --direction 1e300)

# Outputs that are not regular files are not replaced.
file(REMOVE ${WORK}/target.svg ${WORK}/link.svg)
file(WRITE ${WORK}/target.svg "kept")
file(CREATE_LINK ${WORK}/target.svg ${WORK}/link.svg SYMBOLIC)
expect_usage_error(fly "--svg ${WORK}/link.svg is a symbolic link: kenka replaces only regular files" --seconds 1 --svg ${WORK}/link.svg)
file(READ ${WORK}/target.svg kept)
if(NOT kept MATCHES "^kept$" OR NOT IS_SYMLINK ${WORK}/link.svg)
  message(FATAL_ERROR "fly --svg wrote through or over a link")
endif()
expect_usage_error(fly "--csv /dev/full is a character device" --seconds 1 --csv /dev/full)
expect_usage_error(match "--record /dev/null is a character device" --seconds 1 --record /dev/null)

# "-" is standard output; a FIFO is written directly (its reader runs beside kenka: CMake runs
# the COMMANDs of one execute_process together, as a pipeline; the reader comes first, so that
# kenka's own summary has somewhere to go once the reader is done).
execute_process(COMMAND ${KENKA} fly --seconds 1 --csv - RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "^t_s," OR NOT out MATCHES "\n0.50")
  message(FATAL_ERROR "fly --csv - (${rc}):\n${out}\n${err}")
endif()
file(REMOVE ${WORK}/csv.fifo)
execute_process(COMMAND mkfifo ${WORK}/csv.fifo RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "mkfifo failed")
endif()
execute_process(COMMAND sh -c "cat \"$0\" > \"$1\"" ${WORK}/csv.fifo ${WORK}/from-fifo.csv
  COMMAND ${KENKA} fly --seconds 1 --csv ${WORK}/csv.fifo
  RESULTS_VARIABLE rcs OUTPUT_VARIABLE summary ERROR_VARIABLE err TIMEOUT 60)
file(READ ${WORK}/from-fifo.csv out)
if(NOT rcs MATCHES "^0;0$" OR NOT out MATCHES "t_s," OR NOT out MATCHES "\n0.50" OR NOT summary MATCHES "state hash")
  message(FATAL_ERROR "fly --csv FIFO (${rcs}):\n${out}\n${err}")
endif()
file(REMOVE ${WORK}/csv.fifo ${WORK}/from-fifo.csv ${WORK}/target.svg ${WORK}/link.svg)
