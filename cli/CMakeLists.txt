add_executable(kenka main.cpp fly_command.cpp flight_svg.cpp args.cpp atomic_file.cpp)
target_link_libraries(kenka PRIVATE kenka_core)
# The release build puts the program at build/<preset>/kenka.
set_target_properties(kenka PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}")
