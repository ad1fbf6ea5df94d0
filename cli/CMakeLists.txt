# OpenCV for the wind pictures: only the modules that run headless (no highgui).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
add_executable(kenka main.cpp fly_command.cpp wind_command.cpp match_command.cpp replay_command.cpp replay_render_command.cpp host_command.cpp client_commands.cpp spectate_command.cpp flight_svg.cpp wind_picture.cpp args.cpp atomic_file.cpp rejoin_file.cpp certs_command.cpp match_authority.cpp trust_options.cpp kite_command.cpp results_command.cpp serve_command.cpp serve_metrics.cpp list_command.cpp)
target_link_libraries(kenka PRIVATE kenka_core kenka_studio kenka_server kenka_client kenka_render kenka_web kenka_view kenka_results opencv_core opencv_imgproc opencv_imgcodecs
  nlohmann_json::nlohmann_json OpenSSL::Crypto civetweb::civetweb)
target_include_directories(kenka PRIVATE ${PROJECT_SOURCE_DIR})  # "cli/args.hpp", "client/play_loop.hpp"
target_include_directories(kenka SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
# The release build puts the program at build/<preset>/kenka.
set_target_properties(kenka PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}")
target_compile_definitions(kenka PRIVATE KENKA_VERSION="${PROJECT_VERSION}")

# `cmake --install build/release --prefix P` (issue #36): the program in P/bin, its assets in
# P/share/kenka/assets, where it finds them beside itself; the licence and the docs beside.
include(GNUInstallDirs)
install(TARGETS kenka RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/assets/ DESTINATION ${CMAKE_INSTALL_DATADIR}/kenka/assets)
# The service's unit where systemd looks for a local one (/usr/local/lib/systemd/system); its
# ExecStart names /usr/local/bin/kenka (docs/operations.md, "As a service").
install(FILES ${PROJECT_SOURCE_DIR}/scripts/kenka-serve.service DESTINATION lib/systemd/system)
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR} FILES_MATCHING PATTERN "*.md")
