# The client side of a match: finding and joining it over DDS, the local copy of the world, the
# force loop between the haptic feed and the player's device, and the haptic player that owns
# the device and that loop.
add_library(kenka_client
  browser_device.cpp
  force_loop.cpp
  haptic_player.cpp
  line_end_model.cpp
  match_client.cpp
  match_directory.cpp
  play_loop.cpp
  tick_clock.cpp
  world_view.cpp
)
# The repository's root is the include root: "client/match_client.hpp".
target_include_directories(kenka_client PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(kenka_client PUBLIC kenka_protocol kenka_haptics PRIVATE nlohmann_json::nlohmann_json)
add_subdirectory(render)
add_subdirectory(web)
add_subdirectory(view)
