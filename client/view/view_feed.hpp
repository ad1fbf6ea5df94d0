// What the play loop hands the player's view from its client: the world to draw, with the
// player's hand and the near end of their line where the device has them now, and the HUD's
// facts. Kept apart from PlayerView so that the view can be fed by a test without a network.
#pragma once

#include <deque>
#include <string>

#include "client/match_client.hpp"
#include "client/view/player_view.hpp"

namespace kenka::client {

// The world for a frame: the other kites interpolated to `display_tick` (as a spectator sees
// them), the player's own as the freshest snapshot has it, and the player's hand placed from
// `workspace_now` (the device's newest position, in device metres) the way the host places it
// (ground under the body, the shoulder, the match's workspace scale). The wind is left out: the
// picture does not draw it and a copy a frame would cost megabytes.
State view_state(const WorldView& world, int me, double display_tick, const Vec3& workspace_now);

// The HUD's facts for the player `me` of `c`, the last few events (newest last), whose line
// touches the player's now ("" for none), and the reel rate last sent (> 0 out).
ViewFacts view_facts(const MatchClient& c, const std::deque<std::string>& events, const std::string& touching,
                     double reel_rate_m_s);

}  // namespace kenka::client
