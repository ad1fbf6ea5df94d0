# OpenCV for the wind pictures: only the modules that run headless (no highgui).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
add_executable(kenka main.cpp fly_command.cpp wind_command.cpp match_command.cpp replay_command.cpp replay_render_command.cpp host_command.cpp client_commands.cpp spectate_command.cpp flight_svg.cpp wind_picture.cpp args.cpp atomic_file.cpp rejoin_file.cpp certs_command.cpp match_authority.cpp trust_options.cpp kite_command.cpp)
target_link_libraries(kenka PRIVATE kenka_core kenka_studio kenka_server kenka_client kenka_render kenka_web kenka_view opencv_core opencv_imgproc opencv_imgcodecs
  nlohmann_json::nlohmann_json OpenSSL::Crypto)
target_include_directories(kenka PRIVATE ${PROJECT_SOURCE_DIR})  # "cli/args.hpp", "client/play_loop.hpp"
target_include_directories(kenka SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
# The release build puts the program at build/<preset>/kenka.
set_target_properties(kenka PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}")
