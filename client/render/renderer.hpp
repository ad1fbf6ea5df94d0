// Renders the fight off-screen: an OpenGL 3.3 core context on EGL (egl_context.hpp), a
// framebuffer object of the frame's size, one shader for the sky and one for everything else
// (lit, ground, washi, unlit, and the sails' own pictures), the frame read back into an OpenCV image with the
// HUD drawn over it (player names, line tension, score, clock).
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "client/render/camera.hpp"
#include "client/render/egl_context.hpp"
#include "client/render/scene.hpp"

namespace kenka::render {

struct HudLine {
  std::string name;
  double score = 0.0, tension_n = 0.0;
  bool cut = false, down = false;
};
struct Hud {
  bool show = true;
  double clock_s = 0.0;
  double left_s = -1.0;  // match time left, when known
  std::vector<HudLine> players;
  std::string title;
};

// The HUD's lines from a world (names from the config where given).
Hud hud_of(const MatchConfig* config, const State& state, double t_s, double dt_s);

class Renderer {
 public:
  // Throws RenderError (no EGL, a shader that does not compile, an incomplete framebuffer).
  Renderer(int width, int height);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // The arena changes rarely: built once (again when called again).
  void set_arena(const SceneSource& src);
  // One frame: BGR, width x height, top row first.
  cv::Mat render(const SceneSource& src, const Camera& cam, const Hud& hud);
  // Where a world point lands in the last frame's image (pixels; behind the camera: false).
  bool project(const Vec3& world, cv::Point2d& px) const;

  int width() const { return w_; }
  int height() const { return h_; }
  const std::string& description() const { return ctx_.description(); }
  // The sails' own pictures drawn so far (one a distinct picture).
  int sail_pictures() const { return static_cast<int>(sail_paths_.size()); }

 private:
  // The layer of the sail picture named `key`: the PNG bytes `png` (the match's), else the file
  // at `path` (a design's texture_path), decoded the first time it is asked for; -1 where it
  // cannot be (said once on stderr; the sail is drawn as washi).
  int sail_layer(const std::string& key, const std::string* png, const std::string& path);

  EglContext ctx_;
  int w_, h_;
  unsigned fbo_ = 0, colour_rb_ = 0, depth_rb_ = 0, vao_ = 0, static_vbo_ = 0, dynamic_vbo_ = 0, sky_vao_ = 0;
  unsigned mesh_prog_ = 0, sky_prog_ = 0;
  unsigned sail_tex_ = 0;                  // a 2D array texture, one layer a design's picture
  std::vector<std::string> sail_paths_;    // the key of each layer
  std::vector<std::string> failed_paths_;  // pictures that could not be read, not tried again
  std::vector<int> sail_layers_;           // this frame's, one a flier
  int static_count_ = 0;
  Eigen::Matrix4d vp_ = Eigen::Matrix4d::Identity();
  std::vector<Vertex> scratch_;
  std::vector<unsigned char> pixels_;
};

}  // namespace kenka::render
