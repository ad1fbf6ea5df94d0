// A replay rendered to a video, headless: the match re-simulated from its config and inputs,
// a frame every 1/fps s of match time drawn off-screen and encoded.
#pragma once

#include <functional>
#include <string>

#include "client/render/camera.hpp"
#include "kenka/replay.hpp"

namespace kenka::render {

struct RenderSettings {
  int width = 1280, height = 720;
  double fps = 30.0;
  CameraChoice camera;
  double from_s = 0.0, to_s = -1.0;  // to_s < 0: to the end
  bool hud = true;
  bool wind = false;  // drifting streaks that show the wind
};

struct RenderProgress {
  long frame = 0, frames = 0;
  double match_s = 0.0;
};

struct RenderResult {
  long frames = 0;
  int sail_pictures = 0;  // the sails' own pictures drawn (the replay's texture chunks)
  std::string codec, renderer;
  double render_ms_per_frame = 0.0, encode_ms_per_frame = 0.0, simulate_ms_per_frame = 0.0;
};

// Throws RenderError or ReplayError. `progress` is told after each frame.
RenderResult render_replay(const Replay& replay, const AeroTable& aero, const std::string& out_path,
                           const RenderSettings& s, const std::function<void(const RenderProgress&)>& progress);

}  // namespace kenka::render
