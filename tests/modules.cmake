# The modules outside the core (docs/architecture.md, "Host and clients"): the protocol that
# both sides speak includes neither side; the host includes nothing of the client nor the client
# of the host; none of them includes the command line. Includes name their module's folder from
# the repository's root ("protocol/topics.hpp"); the core's public headers are kenka/... The
# kite studio (studio/) includes the core only.
# Usage: cmake -DROOT=<repository> -P modules.cmake
set(forbidden_protocol server client cli)
set(forbidden_server client cli)
set(forbidden_client server cli)
# The kite studio (designs from pictures) stands on the core alone.
set(forbidden_studio protocol server client cli)
# Results and ratings stand on the core alone too.
set(forbidden_results protocol server client cli studio)

set(problems "")
set(checked 0)
foreach(module protocol server client studio results)
  file(GLOB_RECURSE files RELATIVE "${ROOT}" "${ROOT}/${module}/*.cpp" "${ROOT}/${module}/*.hpp")
  if(NOT files)
    message(FATAL_ERROR "modules: no sources under ${ROOT}/${module}")
  endif()
  foreach(f IN LISTS files)
    file(STRINGS "${ROOT}/${f}" includes REGEX "^#include \"")
    foreach(line IN LISTS includes)
      string(REGEX REPLACE "^#include \"([^\"]+)\".*" "\\1" path "${line}")
      math(EXPR checked "${checked} + 1")
      if(NOT path MATCHES "/")
        string(APPEND problems "  ${f}: #include \"${path}\" does not name its folder\n")
        continue()
      endif()
      foreach(other IN LISTS forbidden_${module})
        if(path MATCHES "^${other}/")
          string(APPEND problems "  ${f} (${module}) includes ${path}\n")
        endif()
      endforeach()
    endforeach()
  endforeach()
endforeach()
if(problems)
  message(FATAL_ERROR "modules broken:\n${problems}")
endif()
message(STATUS "modules: ${checked} includes in protocol/, server/, client/, studio/, results/, none across")
