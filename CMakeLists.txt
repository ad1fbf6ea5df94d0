cmake_minimum_required(VERSION 3.25)
# C as well as C++: the DDS type code that idlc generates later is C.
project(kenka VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(KENKA_WERROR "Treat warnings as errors" ON)
option(KENKA_BUILD_TESTS "Build the tests" ON)
option(KENKA_BUILD_BENCH "Build the benchmarks" ON)

# Determinism: no fused multiply-add contraction, no fast-math, anywhere.
add_compile_options(-ffp-contract=off -fno-fast-math -Wall -Wextra)
if(KENKA_WERROR)
  add_compile_options(-Werror)
endif()
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 reports false -Wrestrict on std::string at -O3 (GCC bug 105329).
  add_compile_options(-Wno-restrict)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
# The fight: FCL for the contacts (its CMake target; not pkg-config, which forces -std=c++11),
# Box2D for the players on the ground.
find_package(fcl 0.7 REQUIRED)
find_package(box2d 2.4 REQUIRED)

set(KENKA_ASSET_DIR "${CMAKE_CURRENT_SOURCE_DIR}/assets" CACHE PATH
    "Where kenka finds its assets when KENKA_ASSETS is not set")

# The build id that replays carry: the commit this tree was configured from, "+dirty" with
# uncommitted changes (re-run cmake after committing to refresh it).
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
                OUTPUT_VARIABLE KENKA_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE kenka_git_rc)
if(NOT kenka_git_rc EQUAL 0 OR KENKA_GIT_COMMIT STREQUAL "")
  set(KENKA_GIT_COMMIT "unknown")
else()
  execute_process(COMMAND git diff --quiet HEAD WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR} RESULT_VARIABLE kenka_dirty ERROR_QUIET)
  if(NOT kenka_dirty EQUAL 0)
    string(APPEND KENKA_GIT_COMMIT "+dirty")
  endif()
endif()
set(KENKA_BUILD_ID "kenka-${PROJECT_VERSION}-${KENKA_GIT_COMMIT}")

add_subdirectory(core)
add_subdirectory(cli)

if(KENKA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(KENKA_BUILD_BENCH)
  add_subdirectory(bench)
endif()
