# libFuzzer harnesses, one per decoder (issue #34; README.md here, scripts/fuzz.sh runs them).
# Built by the fuzz preset (clang, -fsanitize=fuzzer-no-link,address,undefined on all the
# code); each harness links libFuzzer's main with -fsanitize=fuzzer and only the libraries it
# needs. `kenka_fuzz` builds them all and the seed tool.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "KENKA_FUZZ wants clang (libFuzzer): use the fuzz preset")
endif()

add_custom_target(kenka_fuzz)

function(kenka_fuzz_target name)
  add_executable(${name}_fuzz ${name}_fuzz.cpp)
  target_include_directories(${name}_fuzz PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name}_fuzz PRIVATE KENKA_FUZZ_ASSETS="${PROJECT_SOURCE_DIR}/assets"
                                                  KENKA_FUZZ_SOURCE="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${name}_fuzz PRIVATE ${ARGN})
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
  add_dependencies(kenka_fuzz ${name}_fuzz)
  # The seed corpus, each file run once (no fuzzing): what the harness accepted when it was
  # written must still pass.
  file(GLOB seeds CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}/*)
  if(seeds)
    add_test(NAME fuzz.${name}.corpus COMMAND ${name}_fuzz -rss_limit_mb=2048 ${seeds})
    set_tests_properties(fuzz.${name}.corpus PROPERTIES LABELS fuzz TIMEOUT 300)
  endif()
endfunction()

kenka_fuzz_target(replay kenka_core)
kenka_fuzz_target(keyframe kenka_core)
kenka_fuzz_target(config kenka_core)
kenka_fuzz_target(kite kenka_core)
kenka_fuzz_target(arena kenka_core)
kenka_fuzz_target(pgm kenka_core)
kenka_fuzz_target(snapshot kenka_client)
kenka_fuzz_target(idl kenka_server kenka_client)
kenka_fuzz_target(browser_control kenka_client)
kenka_fuzz_target(picture kenka_studio)
kenka_fuzz_target(result kenka_results)
kenka_fuzz_target(rotation kenka_server)

# The seed tool (tests/CMakeLists.txt: in every build, so that seeds are remade without clang).
add_dependencies(kenka_fuzz kenka_fuzz_seeds)
