# What a browser is served (issue #32): the pictures as Motion JPEG and over a WebSocket, and the
# page's messages back, on civetweb (docs/architecture.md says why civetweb).
add_library(kenka_web
  frame_server.cpp
)
target_include_directories(kenka_web PUBLIC ${PROJECT_SOURCE_DIR})  # "client/web/frame_server.hpp"
target_link_libraries(kenka_web PRIVATE civetweb::civetweb)
