find_package(benchmark 1.5 REQUIRED)
# Bullet in double precision, like kenka's core: the float64 build Debian ships beside the
# float one, described by BulletConfig-float64.cmake next to BulletConfig.cmake.
find_package(Bullet CONFIG REQUIRED)
include(${Bullet_DIR}/BulletConfig-float64.cmake)

add_executable(kenka_bench flight_bench.cpp line_vs_bullet_bench.cpp match_bench.cpp wind_bench.cpp)
target_link_libraries(kenka_bench PRIVATE kenka_core benchmark::benchmark_main)
target_include_directories(kenka_bench SYSTEM PRIVATE ${BULLET_ROOT_DIR}/${BULLET_INCLUDE_DIR})
target_compile_definitions(kenka_bench PRIVATE ${BULLET_DEFINITIONS} KENKA_BENCH_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets")
# Only what the rope needs (Debian's float64 build has no BulletInverseDynamics).
foreach(lib BulletSoftBody-float64 BulletDynamics-float64 BulletCollision-float64 LinearMath-float64)
  find_library(KENKA_BULLET_${lib} ${lib} HINTS ${BULLET_ROOT_DIR}/${BULLET_LIBRARY_DIRS} REQUIRED)
  target_link_libraries(kenka_bench PRIVATE ${KENKA_BULLET_${lib}})
endforeach()

# Rendering (issue #7): its own program, so that kenka_bench needs no EGL.
add_executable(kenka_render_bench render_bench.cpp)
target_link_libraries(kenka_render_bench PRIVATE kenka_render benchmark::benchmark_main)

# The trust model's costs (issue #33): the protocol's seals against the streams they ride on.
add_executable(kenka_trust_bench trust_bench.cpp)
target_link_libraries(kenka_trust_bench PRIVATE kenka_protocol benchmark::benchmark_main)
target_compile_definitions(kenka_trust_bench PRIVATE KENKA_BENCH_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets")

# Replays that scale (issue #34): the standard match recorded, its bytes against version 1's,
# and `kenka replay verify` on it as a child process (time, peak memory).
add_executable(kenka_replay_bench replay_bench.cpp)
target_link_libraries(kenka_replay_bench PRIVATE kenka_core)
target_compile_definitions(kenka_replay_bench PRIVATE KENKA_BENCH_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets"
                           KENKA_BENCH_CLI="$<TARGET_FILE:kenka>")

# The kite studio (issue #35): from-image on a 4000 x 3000 photo against its decoding alone, and
# the tune's flights a second on one thread and on all of them.
add_executable(kenka_studio_bench studio_bench.cpp)
target_link_libraries(kenka_studio_bench PRIVATE kenka_studio opencv_imgcodecs opencv_imgproc benchmark::benchmark_main)
target_compile_definitions(kenka_studio_bench PRIVATE KENKA_BENCH_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets")

# Results writes a second (issue #36): a match of 8 players and its ratings into SQLite and into
# PostgreSQL (bench/results_bench.sh starts a server), against the spool's own write of the
# same result (one file, fsync, rename) in the same run.
add_executable(kenka_results_bench results_bench.cpp)
target_link_libraries(kenka_results_bench PRIVATE kenka_results)
