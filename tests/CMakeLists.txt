find_package(GTest 1.10 REQUIRED)
include(GoogleTest)

add_executable(kenka_core_tests
  core/aero_table_test.cpp
  core/arena_test.cpp
  core/chain_drag_test.cpp
  core/chain_test.cpp
  core/design_rules_test.cpp
  core/fast_projection_test.cpp
  core/hand_feel_test.cpp
  core/joint_projection_test.cpp
  core/flier_finite_test.cpp
  core/flight_test.cpp
  core/height_map_test.cpp
  core/integrate_test.cpp
  core/keyframe_planes_test.cpp
  core/kite_design_test.cpp
  core/kite_model_test.cpp
  core/line_contacts_test.cpp
  core/line_crossing_test.cpp
  core/match_test.cpp
  core/percentile_test.cpp
  core/output_file_test.cpp
  core/regular_file_test.cpp
  core/replay_hostile_test.cpp
  core/replay_test.cpp
  core/retry_islands_test.cpp
  core/spar_bending_test.cpp
  core/state_check_test.cpp
  core/state_fields_test.cpp
  core/step_test.cpp
  core/step_workspace_test.cpp
  core/tension_predictor_test.cpp
  core/tridiagonal_test.cpp
  core/wear_record_test.cpp
  core/wind_test.cpp
  core/wind_grid_test.cpp
  core/wind_advection_test.cpp
  core/wind_multigrid_test.cpp
  core/wind_projection_test.cpp
  core/wind_viscosity_test.cpp
  core/zstd_frame_test.cpp
)
# The repository's root ("tests/fixture.hpp") and the core's private headers ("step/stages.hpp").
target_include_directories(kenka_core_tests PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/core/src)
target_link_libraries(kenka_core_tests PRIVATE kenka_core fcl zstd::libzstd_shared GTest::gtest_main)
target_compile_definitions(kenka_core_tests PRIVATE KENKA_TEST_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets"
  KENKA_TEST_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
gtest_discover_tests(kenka_core_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "KENKA_ASSETS=${PROJECT_SOURCE_DIR}/assets")

# The bots' trials: whole matches, minutes each (label `trials`; the asan preset skips them).
add_executable(kenka_trials trials/bot_trials_test.cpp)
target_include_directories(kenka_trials PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(kenka_trials PRIVATE kenka_core GTest::gtest_main)
target_compile_definitions(kenka_trials PRIVATE KENKA_TEST_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets")
gtest_discover_tests(kenka_trials DISCOVERY_TIMEOUT 60 PROPERTIES LABELS trials
  ENVIRONMENT "KENKA_ASSETS=${PROJECT_SOURCE_DIR}/assets")

# The command-line program, run as a user runs it.
add_test(NAME core.layers COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR}/core/src
  -P ${CMAKE_CURRENT_SOURCE_DIR}/core/layers.cmake)
add_test(NAME modules.includes COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/modules.cmake)
add_test(NAME cli.json COMMAND ${CMAKE_COMMAND} -DKENKA=$<TARGET_FILE:kenka>
  -DSOURCE=${PROJECT_SOURCE_DIR}/assets/kites/rectangle.kite -DWORK=${CMAKE_CURRENT_BINARY_DIR}/json_cli
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/json_cli.cmake)
# kenka_expect_output(NAME PATTERN ARGS...): `kenka ARGS` must exit 0 and print PATTERN (ctest's
# PASS_REGULAR_EXPRESSION alone would ignore the exit status).
function(kenka_expect_output name pattern)
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} "-DPATTERN=${pattern}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect_output.cmake -- $<TARGET_FILE:kenka> ${ARGN})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "KENKA_ASSETS=${PROJECT_SOURCE_DIR}/assets")
endfunction()
kenka_expect_output(cli.fly_help "usage: kenka fly" fly --help)
kenka_expect_output(cli.fly_json "\"settled\":true.*\"state_hash\":\"[0-9a-f]+\"" fly --seconds 20 --json)
add_test(NAME cli.fly_bad_kite_file COMMAND ${CMAKE_COMMAND}
  -DKENKA=$<TARGET_FILE:kenka> -DSRC=${CMAKE_CURRENT_SOURCE_DIR}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/fly_errors.cmake)
add_test(NAME cli.results COMMAND ${CMAKE_COMMAND} -DKENKA=$<TARGET_FILE:kenka> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/results_cli
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/results_cli.cmake)
set_tests_properties(cli.results PROPERTIES ENVIRONMENT "KENKA_ASSETS=${PROJECT_SOURCE_DIR}/assets")
add_test(NAME cli.install COMMAND ${CMAKE_COMMAND} -DBUILD=${CMAKE_BINARY_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/install_cli
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/install_cli.cmake)
add_test(NAME cli.kite COMMAND ${CMAKE_COMMAND} -DKENKA=$<TARGET_FILE:kenka> -DASSETS=${PROJECT_SOURCE_DIR}/assets
  -DWORK=${CMAKE_CURRENT_BINARY_DIR}/kite_cli -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/kite_cli.cmake)
add_test(NAME cli.readme_example COMMAND ${CMAKE_COMMAND}
  -DKENKA=$<TARGET_FILE:kenka> -DREADME=${PROJECT_SOURCE_DIR}/README.md
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/readme_example.cmake)
set_tests_properties(cli.readme_example PROPERTIES ENVIRONMENT "KENKA_ASSETS=${PROJECT_SOURCE_DIR}/assets")
add_test(NAME cli.wind COMMAND ${CMAKE_COMMAND} -DKENKA=$<TARGET_FILE:kenka> -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/wind_cli.cmake)
add_test(NAME cli.net COMMAND ${CMAKE_COMMAND} -DKENKA=$<TARGET_FILE:kenka> -DFAKE_HD=$<TARGET_FILE:fake_hd>
  -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/cli-net
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/net_cli.cmake)
set_tests_properties(cli.net PROPERTIES ENVIRONMENT "KENKA_ASSETS=${PROJECT_SOURCE_DIR}/assets")
add_test(NAME cli.match COMMAND ${CMAKE_COMMAND} -DKENKA=$<TARGET_FILE:kenka> -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/match_cli.cmake)
add_test(NAME cli.hostile COMMAND ${CMAKE_COMMAND} -DKENKA=$<TARGET_FILE:kenka> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/hostile_cli
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/hostile_cli.cmake)
set_tests_properties(cli.hostile PROPERTIES ENVIRONMENT "KENKA_ASSETS=${PROJECT_SOURCE_DIR}/assets")
# The fuzz corpus's seed tool (not a harness: a plain program; tests/fuzz/README.md): writes
# tests/fuzz/corpus/ from real files and recordings.
add_executable(kenka_fuzz_seeds fuzz/make_seeds.cpp)
target_include_directories(kenka_fuzz_seeds PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(kenka_fuzz_seeds PRIVATE KENKA_FUZZ_ASSETS="${PROJECT_SOURCE_DIR}/assets"
                                                    KENKA_FUZZ_SOURCE="${PROJECT_SOURCE_DIR}")
target_link_libraries(kenka_fuzz_seeds PRIVATE kenka_protocol kenka_core kenka_studio kenka_results opencv_imgcodecs opencv_imgproc)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 at -O3 reports false -Warray-bounds and -Wstringop-overread inside std::vector::insert (cdr_support.hpp's
  # copy of a sample's bytes), as it does -Wrestrict (the top CMakeLists.txt).
  target_compile_options(kenka_fuzz_seeds PRIVATE -Wno-array-bounds -Wno-stringop-overread)
endif()
# The fuzz corpus's seeds and regression files through the commands that read them (issue #34).
add_test(NAME cli.corpus COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/corpus_cli.sh $<TARGET_FILE:kenka>
  ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus_cli)
set_tests_properties(cli.corpus PROPERTIES ENVIRONMENT "KENKA_ASSETS=${PROJECT_SOURCE_DIR}/assets" TIMEOUT 1200)
add_test(NAME cli.replay COMMAND ${CMAKE_COMMAND} -DKENKA=$<TARGET_FILE:kenka> -DWORK=${CMAKE_CURRENT_BINARY_DIR}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/replay_cli.cmake)
# The golden replays (made by scripts/make-golden-replays.sh): the headless match replay tests.
file(GLOB kenka_golden_replays ${CMAKE_CURRENT_SOURCE_DIR}/replays/*.kenkarpl)
foreach(replay ${kenka_golden_replays})
  get_filename_component(name ${replay} NAME_WE)
  kenka_expect_output(replay.${name} "verified: [0-9]+ ticks replayed" replay verify ${replay})
endforeach()
set_tests_properties(cli.wind cli.match cli.replay PROPERTIES ENVIRONMENT "KENKA_ASSETS=${PROJECT_SOURCE_DIR}/assets")

# The protocol, the host's gate and the client's world, without a network (also under ASan).
add_executable(kenka_net_tests protocol/snapshot_codec_test.cpp protocol/snapshot_planner_test.cpp
  protocol/keys_test.cpp protocol/wire_auth_test.cpp
  server/input_gate_test.cpp server/player_name_test.cpp server/send_pacer_test.cpp server/rotation_test.cpp
  server/match_registry_test.cpp client/tick_clock_test.cpp client/world_view_test.cpp client/match_directory_test.cpp)
target_include_directories(kenka_net_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(kenka_net_tests PRIVATE kenka_server kenka_client GTest::gtest_main)
target_compile_definitions(kenka_net_tests PRIVATE KENKA_TEST_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets")
gtest_discover_tests(kenka_net_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "KENKA_ASSETS=${PROJECT_SOURCE_DIR}/assets")

# What `kenka join` keeps for a rejoin (issue #33): the command line's file, on its own.
add_executable(kenka_rejoin_file_tests cli/rejoin_file_test.cpp ${PROJECT_SOURCE_DIR}/cli/rejoin_file.cpp
  ${PROJECT_SOURCE_DIR}/cli/atomic_file.cpp)
target_include_directories(kenka_rejoin_file_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(kenka_rejoin_file_tests PRIVATE kenka_protocol nlohmann_json::nlohmann_json GTest::gtest_main)
gtest_discover_tests(kenka_rejoin_file_tests DISCOVERY_TIMEOUT 60)

# The secure mode's match authority (issue #33), checked with OpenSSL as a second method; and
# the tool that makes an expired identity for the secure mode's network test.
add_library(kenka_match_authority STATIC ${PROJECT_SOURCE_DIR}/cli/match_authority.cpp ${PROJECT_SOURCE_DIR}/cli/atomic_file.cpp)
target_include_directories(kenka_match_authority PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(kenka_match_authority PUBLIC kenka_core OpenSSL::Crypto)
add_executable(kenka_match_authority_tests cli/match_authority_test.cpp)
target_link_libraries(kenka_match_authority_tests PRIVATE kenka_match_authority GTest::gtest_main)
gtest_discover_tests(kenka_match_authority_tests DISCOVERY_TIMEOUT 60)
add_executable(kenka_cert_tool net/cert_tool.cpp)
target_link_libraries(kenka_cert_tool PRIVATE kenka_match_authority)

# The device layer and the force loop (issue #6): the PHANTOM backend against a fake HD library
# built here, the simulated device, the safety stage, the line end's model.
add_library(fake_hd SHARED haptics/fake_hd.c)
target_compile_options(fake_hd PRIVATE -Wno-unused-function)
target_link_libraries(fake_hd PRIVATE Threads::Threads m)
add_executable(kenka_haptics_tests
  haptics/force_safety_test.cpp
  haptics/input_devices_test.cpp
  haptics/phantom_device_test.cpp
  haptics/sim_device_test.cpp
  client/browser_device_test.cpp
  client/force_loop_test.cpp
  client/line_end_model_test.cpp
)
target_include_directories(kenka_haptics_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(kenka_haptics_tests PRIVATE kenka_client GTest::gtest_main)
target_compile_definitions(kenka_haptics_tests PRIVATE KENKA_FAKE_HD="$<TARGET_FILE:fake_hd>"
  KENKA_TEST_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets")
add_dependencies(kenka_haptics_tests fake_hd)
gtest_discover_tests(kenka_haptics_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "KENKA_ASSETS=${PROJECT_SOURCE_DIR}/assets")

# Off-screen rendering (issue #7): a fixed scene against a pinhole camera and a golden image,
# replays rendered to video and decoded (test_environment.cpp: Mesa's cache and ASan's leak check).
add_executable(kenka_render_tests client/render/camera_test.cpp client/render/renderer_test.cpp
  client/render/replay_render_test.cpp client/render/test_environment.cpp client/render/wind_streaks_test.cpp)
target_include_directories(kenka_render_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(kenka_render_tests PRIVATE kenka_render GTest::gtest_main)
target_compile_definitions(kenka_render_tests PRIVATE KENKA_TEST_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets"
  KENKA_TEST_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
gtest_discover_tests(kenka_render_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "KENKA_ASSETS=${PROJECT_SOURCE_DIR}/assets")

# The kite studio (issue #35): designs from the shipped drawings, the pictures refused, and the
# tune of badly bridled shipped designs.
add_executable(kenka_studio_tests studio/from_image_test.cpp studio/kite_tune_test.cpp)
target_include_directories(kenka_studio_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(kenka_studio_tests PRIVATE kenka_studio opencv_imgcodecs opencv_imgproc GTest::gtest_main)
target_compile_definitions(kenka_studio_tests PRIVATE KENKA_TEST_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets")
gtest_discover_tests(kenka_studio_tests DISCOVERY_TIMEOUT 60)

# Results and ratings (issue #36): on real SQLite files (the test holds a lock itself).
find_package(SQLite3 REQUIRED)
add_executable(kenka_results_tests results/glicko2_test.cpp results/result_store_test.cpp)
target_link_libraries(kenka_results_tests PRIVATE kenka_results SQLite::SQLite3 GTest::gtest_main)
gtest_discover_tests(kenka_results_tests DISCOVERY_TIMEOUT 60)
# ... and on a real PostgreSQL, which tests/results/postgres.sh starts (not as root) and stops:
# the store's tests, then a server whose database is stopped mid-match.
find_package(PkgConfig REQUIRED)
pkg_check_modules(TEST_LIBPQ REQUIRED IMPORTED_TARGET libpq)
add_executable(kenka_postgres_tests results/postgres_store_test.cpp)
target_link_libraries(kenka_postgres_tests PRIVATE kenka_results PkgConfig::TEST_LIBPQ GTest::gtest_main)
add_test(NAME results.postgres COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/results/postgres.sh)
set_tests_properties(results.postgres PROPERTIES LABELS net TIMEOUT 300 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE
  ENVIRONMENT "KENKA=$<TARGET_FILE:kenka>;PG_TESTS=$<TARGET_FILE:kenka_postgres_tests>;KENKA_ASSETS=${PROJECT_SOURCE_DIR}/assets;WORK=${CMAKE_CURRENT_BINARY_DIR}/net")

# What a browser is served (issue #32): the page, the stream and the WebSocket, with civetweb's
# own WebSocket client as the peer and raw bytes as the hostile one.
add_executable(kenka_web_tests client/web/frame_server_test.cpp)
target_include_directories(kenka_web_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(kenka_web_tests PRIVATE kenka_web civetweb::civetweb GTest::gtest_main)
gtest_discover_tests(kenka_web_tests DISCOVERY_TIMEOUT 60)

# The player's view (issue #32): a real match's state drawn by the EGL renderer and served over
# civetweb, read back by civetweb's WebSocket client.
add_executable(kenka_view_tests client/view/player_view_test.cpp client/render/test_environment.cpp)
target_include_directories(kenka_view_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(kenka_view_tests PRIVATE kenka_view civetweb::civetweb nlohmann_json::nlohmann_json
  GTest::gtest_main)
target_compile_definitions(kenka_view_tests PRIVATE KENKA_TEST_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets"
  KENKA_TEST_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
gtest_discover_tests(kenka_view_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "KENKA_ASSETS=${PROJECT_SOURCE_DIR}/assets")

# The network (issue #5): real processes on real DDS over loopback, each test on its own domain.
add_executable(kenka_rogue net/rogue_client.cpp)
target_link_libraries(kenka_rogue PRIVATE kenka_client)
add_executable(kenka_mjpeg_reader net/mjpeg_reader.cpp)
target_include_directories(kenka_mjpeg_reader PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(kenka_mjpeg_reader PRIVATE kenka_render)  # for OpenCV's imgcodecs and videoio
foreach(t match_with_bot_processes killed_bot rogue_client late_join python_peer haptic_join spectate browser_join
    rogue_hash takeover host_gone dup_host python_rogue secure_match own_kite serve serve_stop serve_secure)
  add_test(NAME net.${t} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/net/${t}.sh)
  set_tests_properties(net.${t} PROPERTIES LABELS net TIMEOUT 300 SKIP_RETURN_CODE 77
    ENVIRONMENT "KENKA=$<TARGET_FILE:kenka>;FAKE_HD=$<TARGET_FILE:fake_hd>;MJPEG_READER=$<TARGET_FILE:kenka_mjpeg_reader>;MESA_SHADER_CACHE_DISABLE=true;KENKA_ROGUE=$<TARGET_FILE:kenka_rogue>;CERT_TOOL=$<TARGET_FILE:kenka_cert_tool>;KENKA_ASSETS=${PROJECT_SOURCE_DIR}/assets;KENKA_IDL=${PROJECT_SOURCE_DIR}/protocol/kenka.idl;WORK=${CMAKE_CURRENT_BINARY_DIR}/net")
endforeach()
# The spectators' test judges the match's tick rate: nothing else runs beside it.
set_tests_properties(net.spectate PROPERTIES RUN_SERIAL TRUE)
# Those whose thresholds depend on the machine's speed (rates, tick periods, late ticks; listed
# with their thresholds in tests/README.md) carry the label `timing` too: on a loaded machine
# rerun a failure of one before concluding.
set_tests_properties(net.match_with_bot_processes net.rogue_client net.haptic_join net.spectate net.host_gone
  PROPERTIES LABELS "net;timing")
