# The player's own view (issue #32): the client's world drawn off-screen on its own thread and
# served to a browser with the HUD as HTML.
add_library(kenka_view
  player_page.cpp
  player_view.cpp
  view_feed.cpp
)
target_include_directories(kenka_view PUBLIC ${PROJECT_SOURCE_DIR})  # "client/view/player_view.hpp"
target_link_libraries(kenka_view PUBLIC kenka_client kenka_render kenka_web PRIVATE nlohmann_json::nlohmann_json)
