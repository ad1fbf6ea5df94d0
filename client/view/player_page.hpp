// The player's page: the picture, and the HUD over it as HTML (sharper than text in the JPEG),
// fed by the WebSocket's state messages; keys 1-3 (or its buttons) choose the camera.
#pragma once

#include <string>

namespace kenka::client {

const std::string& player_page_html();

}  // namespace kenka::client
