# The client side of a match: finding and joining it over DDS, the local copy of the world.
add_library(kenka_client
  match_client.cpp
  play_loop.cpp
  world_view.cpp
)
target_include_directories(kenka_client PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(kenka_client PUBLIC kenka_protocol)
