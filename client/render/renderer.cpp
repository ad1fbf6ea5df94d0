#include "client/render/renderer.hpp"

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace kenka::render {

namespace {

const char* kMeshVs = R"(#version 330 core
layout(location = 0) in vec3 p;
layout(location = 1) in vec3 n;
layout(location = 2) in vec4 c;
layout(location = 3) in vec2 uv;
layout(location = 4) in float material;
uniform mat4 vp;
out vec3 w_pos;
out vec3 w_n;
out vec4 v_c;
out vec2 v_uv;
flat out int v_m;
void main() {
  w_pos = p; w_n = n; v_c = c; v_uv = uv; v_m = int(material + 0.5);
  gl_Position = vp * vec4(p, 1.0);
}
)";

// Materials: 0 lit, 1 ground (a field's patches), 2 washi (paper fibres, a border and a mon,
// the crest, in the middle: procedural, drawn by the shader), 3 unlit, 4 + N the sail's own
// picture in layer N of the sail textures, alpha included (the paper, 3.6). Two-sided light from a
// high sun, and haze towards the horizon colour with distance.
const char* kMeshFs = R"(#version 330 core
in vec3 w_pos;
in vec3 w_n;
in vec4 v_c;
in vec2 v_uv;
flat in int v_m;
uniform vec3 sun;
uniform vec3 eye;
uniform vec3 haze;
uniform sampler2DArray sails;
out vec4 colour;
float hash(vec2 q) { return fract(sin(dot(q, vec2(127.1, 311.7))) * 43758.5453); }
float noise(vec2 q) {
  vec2 i = floor(q), f = fract(q);
  vec2 u = f * f * (3.0 - 2.0 * f);
  return mix(mix(hash(i), hash(i + vec2(1, 0)), u.x), mix(hash(i + vec2(0, 1)), hash(i + vec2(1, 1)), u.x), u.y);
}
void main() {
  vec3 base = v_c.rgb;
  if (v_m == 1) {
    float patchy = noise(w_pos.xy * 0.05) * 0.6 + noise(w_pos.xy * 0.4) * 0.4;
    base *= 0.85 + 0.3 * patchy;
  } else if (v_m == 2) {
    vec2 q = v_uv - vec2(0.5);
    float r = length(q * vec2(1.0, 1.0));
    vec3 paper = vec3(0.96, 0.93, 0.85);
    float fibre = noise(v_uv * vec2(40.0, 160.0)) * 0.08;
    vec3 col = base;
    if (r < 0.22) col = paper;                 // the mon's ground
    if (r < 0.15) col = base * 0.55;           // the mon
    float edge = min(min(v_uv.x, 1.0 - v_uv.x), min(v_uv.y, 1.0 - v_uv.y));
    if (edge < 0.05) col = vec3(0.12, 0.10, 0.10);  // the border band
    base = col * (1.0 - fibre);
  } else if (v_m >= 4) {
    // The sail's own picture: its top row at the outline box's top; see-through where its alpha is.
    vec4 t = texture(sails, vec3(v_uv.x, 1.0 - v_uv.y, float(v_m - 4)));
    if (t.a < 0.5) discard;
    base = t.rgb;
  }
  vec3 lit = base;
  if (v_m != 3) {
    float l = abs(dot(normalize(w_n), sun));
    lit = base * (0.45 + 0.6 * l);
  }
  float d = length(w_pos - eye);
  float fog = clamp((d - 150.0) / 1500.0, 0.0, 0.8);
  colour = vec4(mix(lit, haze, fog), 1.0);
}
)";

const char* kSkyVs = R"(#version 330 core
out vec2 ndc;
void main() {
  vec2 v = vec2((gl_VertexID == 1) ? 3.0 : -1.0, (gl_VertexID == 2) ? 3.0 : -1.0);
  ndc = v;
  gl_Position = vec4(v, 0.999, 1.0);
}
)";

const char* kSkyFs = R"(#version 330 core
in vec2 ndc;
uniform mat4 inv_vp;
uniform vec3 haze;
out vec4 colour;
void main() {
  vec4 a = inv_vp * vec4(ndc, -1.0, 1.0), b = inv_vp * vec4(ndc, 1.0, 1.0);
  vec3 dir = normalize(b.xyz / b.w - a.xyz / a.w);
  float up = clamp(dir.z, 0.0, 1.0);
  vec3 zenith = vec3(0.25, 0.47, 0.80);
  colour = vec4(mix(haze, zenith, pow(up, 0.6)), 1.0);
}
)";

unsigned compile(GLenum kind, const char* src, const char* what) {
  const GLuint s = glCreateShader(kind);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw RenderError(std::string("the ") + what + " shader does not compile: " + log);
  }
  return s;
}

unsigned program(const char* vs, const char* fs, const char* what) {
  const GLuint p = glCreateProgram();
  const GLuint v = compile(GL_VERTEX_SHADER, vs, what), f = compile(GL_FRAGMENT_SHADER, fs, what);
  glAttachShader(p, v);
  glAttachShader(p, f);
  glLinkProgram(p);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetProgramInfoLog(p, sizeof log, nullptr, log);
    throw RenderError(std::string("the ") + what + " shaders do not link: " + log);
  }
  return p;
}

void vertex_layout() {
  const GLsizei stride = sizeof(Vertex);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(Vertex, p)));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(Vertex, n)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(Vertex, c)));
  glEnableVertexAttribArray(3);
  glVertexAttribPointer(3, 2, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(Vertex, uv)));
  glEnableVertexAttribArray(4);
  glVertexAttribPointer(4, 1, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(Vertex, material)));
}

void set_mat4(unsigned prog, const char* name, const Eigen::Matrix4d& m) {
  const Eigen::Matrix4f f = m.cast<float>();  // column-major, as GL wants it
  glUniformMatrix4fv(glGetUniformLocation(prog, name), 1, GL_FALSE, f.data());
}
void set_vec3(unsigned prog, const char* name, const Vec3& v) {
  glUniform3f(glGetUniformLocation(prog, name), static_cast<float>(v.x()), static_cast<float>(v.y()),
              static_cast<float>(v.z()));
}

const Vec3 kHaze(0.78, 0.84, 0.90);

// Sail textures: each picture scaled to one layer of this size; as many layers as players.
constexpr int kSailTexture_px = 512;
constexpr int kSailLayers = 16;
// A texture is a design's (a shared file): read only when it is a regular file of at most this
// (issue #35's host limit is 1 MB; a little room for pictures made elsewhere).
constexpr std::uintmax_t kMaxSailTextureBytes = 4u << 20;

// A picture's bytes (PNG, or anything OpenCV reads where it came from a file) as RGBA rows of
// kSailTexture_px, top row first; empty with `why` set where they do not decode.
cv::Mat decode_sail_texture(const std::vector<unsigned char>& data, std::string& why) {
  cv::Mat img;
  try {
    img = cv::imdecode(data, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    img.release();
  }
  if (img.empty() || img.depth() != CV_8U || img.cols > 4096 || img.rows > 4096) {
    why = "not an 8-bit picture of at most 4096 x 4096";
    return {};
  }
  cv::Mat rgba;
  if (img.channels() == 4) {
    cv::cvtColor(img, rgba, cv::COLOR_BGRA2RGBA);
  } else if (img.channels() == 3) {
    cv::cvtColor(img, rgba, cv::COLOR_BGR2RGBA);
  } else {
    cv::cvtColor(img, rgba, cv::COLOR_GRAY2RGBA);
  }
  cv::resize(rgba, rgba, cv::Size(kSailTexture_px, kSailTexture_px), 0, 0, cv::INTER_AREA);
  return rgba;
}

// The picture at path, so.
cv::Mat read_sail_texture(const std::string& path, std::string& why) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    why = "not a regular file";
    return {};
  }
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (ec || bytes > kMaxSailTextureBytes) {
    why = "over 4 MiB";
    return {};
  }
  std::ifstream in(path, std::ios::binary);
  std::vector<unsigned char> data(bytes);
  if (!in.read(reinterpret_cast<char*>(data.data()), static_cast<std::streamsize>(bytes))) {
    why = "cannot be read";
    return {};
  }
  return decode_sail_texture(data, why);
}

}  // namespace

Hud hud_of(const MatchConfig* config, const State& state, double t_s, double dt_s) {
  Hud h;
  h.clock_s = t_s;
  if (config && config->rules.enabled) h.left_s = std::max(0.0, config->rules.match_s - state.tick * dt_s);
  for (std::size_t i = 0; i < state.fliers.size(); ++i) {
    HudLine l;
    l.name = config && i < config->players.size() ? config->players[i].name : "player " + std::to_string(i);
    l.score = i < state.progress.score.size() ? state.progress.score[i] : 0.0;
    l.tension_n = hand_tension_n(state.fliers[i]);
    l.cut = state.fliers[i].line_cut;
    l.down = i < state.progress.down.size() && state.progress.down[i];
    h.players.push_back(l);
  }
  return h;
}

Renderer::Renderer(int width, int height) : w_(width), h_(height) {
  if (width < 16 || height < 16 || width > 7680 || height > 4320)
    throw RenderError("frame size " + std::to_string(width) + "x" + std::to_string(height) +
                      " is out of range (16x16 to 7680x4320)");
  glGenFramebuffers(1, &fbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glGenRenderbuffers(1, &colour_rb_);
  glBindRenderbuffer(GL_RENDERBUFFER, colour_rb_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w_, h_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_rb_);
  glGenRenderbuffers(1, &depth_rb_);
  glBindRenderbuffer(GL_RENDERBUFFER, depth_rb_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w_, h_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_rb_);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw RenderError("the off-screen framebuffer is incomplete");
  mesh_prog_ = program(kMeshVs, kMeshFs, "scene");
  sky_prog_ = program(kSkyVs, kSkyFs, "sky");
  glGenVertexArrays(1, &vao_);
  glGenVertexArrays(1, &sky_vao_);
  glGenBuffers(1, &static_vbo_);
  glGenBuffers(1, &dynamic_vbo_);
  pixels_.resize(static_cast<std::size_t>(w_) * h_ * 4);
}

Renderer::~Renderer() {
  glDeleteBuffers(1, &static_vbo_);
  glDeleteBuffers(1, &dynamic_vbo_);
  glDeleteVertexArrays(1, &vao_);
  glDeleteVertexArrays(1, &sky_vao_);
  if (sail_tex_ != 0) glDeleteTextures(1, &sail_tex_);
  glDeleteProgram(mesh_prog_);
  glDeleteProgram(sky_prog_);
  glDeleteRenderbuffers(1, &colour_rb_);
  glDeleteRenderbuffers(1, &depth_rb_);
  glDeleteFramebuffers(1, &fbo_);
}

void Renderer::set_arena(const SceneSource& src) {
  scratch_.clear();
  build_arena(src, scratch_);
  glBindBuffer(GL_ARRAY_BUFFER, static_vbo_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(scratch_.size() * sizeof(Vertex)), scratch_.data(),
               GL_STATIC_DRAW);
  static_count_ = static_cast<int>(scratch_.size());
}

int Renderer::sail_layer(const std::string& key, const std::string* png, const std::string& path) {
  for (std::size_t i = 0; i < sail_paths_.size(); ++i)
    if (sail_paths_[i] == key) return static_cast<int>(i);
  if (sail_paths_.size() >= static_cast<std::size_t>(kSailLayers)) return -1;
  std::string why;
  const cv::Mat rgba = png ? decode_sail_texture(std::vector<unsigned char>(png->begin(), png->end()), why)
                           : read_sail_texture(path, why);
  if (rgba.empty()) {
    std::fprintf(stderr, "kenka: the sail's picture %s: %s; the sail is drawn as washi\n", key.c_str(), why.c_str());
    failed_paths_.push_back(key);
    return -1;
  }
  if (sail_tex_ == 0) {
    glGenTextures(1, &sail_tex_);
    glBindTexture(GL_TEXTURE_2D_ARRAY, sail_tex_);
    glTexImage3D(GL_TEXTURE_2D_ARRAY, 0, GL_RGBA8, kSailTexture_px, kSailTexture_px, kSailLayers, 0, GL_RGBA,
                 GL_UNSIGNED_BYTE, nullptr);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  }
  const int layer = static_cast<int>(sail_paths_.size());
  glBindTexture(GL_TEXTURE_2D_ARRAY, sail_tex_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexSubImage3D(GL_TEXTURE_2D_ARRAY, 0, 0, 0, layer, kSailTexture_px, kSailTexture_px, 1, GL_RGBA, GL_UNSIGNED_BYTE,
                  rgba.data);
  // A kite far off is a few pixels: mipmaps, or its picture shimmers.
  glGenerateMipmap(GL_TEXTURE_2D_ARRAY);
  sail_paths_.push_back(key);
  return layer;
}

bool Renderer::project(const Vec3& world, cv::Point2d& px) const {
  const Eigen::Vector4d c = vp_ * Eigen::Vector4d(world.x(), world.y(), world.z(), 1.0);
  if (c.w() <= 1e-9) return false;
  px = cv::Point2d((0.5 * c.x() / c.w() + 0.5) * w_, (0.5 - 0.5 * c.y() / c.w()) * h_);
  return true;
}

cv::Mat Renderer::render(const SceneSource& src, const Camera& cam, const Hud& hud) {
  ctx_.make_current();
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glViewport(0, 0, w_, h_);
  const double aspect = static_cast<double>(w_) / h_;
  vp_ = cam.projection(aspect) * cam.view();
  glClearColor(static_cast<float>(kHaze.x()), static_cast<float>(kHaze.y()), static_cast<float>(kHaze.z()), 1.f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  // The sky, behind everything.
  glDisable(GL_DEPTH_TEST);
  glUseProgram(sky_prog_);
  set_mat4(sky_prog_, "inv_vp", vp_.inverse());
  set_vec3(sky_prog_, "haze", kHaze);
  glBindVertexArray(sky_vao_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  // The world.
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glUseProgram(mesh_prog_);
  set_mat4(mesh_prog_, "vp", vp_);
  set_vec3(mesh_prog_, "sun", Vec3(0.3, -0.4, 0.87).normalized());
  set_vec3(mesh_prog_, "eye", cam.eye);
  set_vec3(mesh_prog_, "haze", kHaze);
  glBindVertexArray(vao_);
  if (static_count_ > 0) {
    glBindBuffer(GL_ARRAY_BUFFER, static_vbo_);
    vertex_layout();
    glDrawArrays(GL_TRIANGLES, 0, static_count_);
  }
  scratch_.clear();
  const double pixel_at_1m = 2.0 * std::tan(0.5 * cam.fov_y_deg * kPi / 180.0) / h_;
  sail_layers_.assign(src.designs.size(), -1);
  for (std::size_t i = 0; i < src.designs.size(); ++i) {
    // The picture the match carries (issue #35), else the one beside the design's file.
    const PlayerConfig* p = src.config && i < src.config->players.size() ? &src.config->players[i] : nullptr;
    const std::string* png = p && !p->texture_png.empty() ? &p->texture_png : nullptr;
    const std::string& path = src.designs[i].texture_path;
    const std::string key = png ? "of the kite '" + p->kite + "' (" + std::to_string(p->texture_fnv) + ")" : path;
    if ((png || !path.empty()) && std::find(failed_paths_.begin(), failed_paths_.end(), key) == failed_paths_.end())
      sail_layers_[i] = sail_layer(key, png, path);
  }
  glUseProgram(mesh_prog_);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D_ARRAY, sail_tex_);
  glUniform1i(glGetUniformLocation(mesh_prog_, "sails"), 0);
  build_fliers(src, cam, pixel_at_1m, scratch_, sail_layers_);
  if (!scratch_.empty()) {
    glBindBuffer(GL_ARRAY_BUFFER, dynamic_vbo_);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(scratch_.size() * sizeof(Vertex)), scratch_.data(),
                 GL_STREAM_DRAW);
    vertex_layout();
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(scratch_.size()));
  }
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w_, h_, GL_RGBA, GL_UNSIGNED_BYTE, pixels_.data());
  if (const GLenum e = glGetError(); e != GL_NO_ERROR) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "OpenGL error 0x%04x while drawing a frame", e);
    throw RenderError(buf);
  }
  cv::Mat rgba(h_, w_, CV_8UC4, pixels_.data()), bgr;
  cv::cvtColor(rgba, bgr, cv::COLOR_RGBA2BGR);
  cv::flip(bgr, bgr, 0);  // GL's rows start at the bottom
  if (!hud.show) return bgr;
  // The HUD: each kite's name where it flies, the table of players, the clock.
  const double scale = h_ / 720.0;
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  const auto text = [&](const std::string& s, cv::Point at, double size, const cv::Scalar& c) {
    cv::putText(bgr, s, at + cv::Point(1, 1), font, size * scale, cv::Scalar(0, 0, 0), std::max(1, int(2 * scale)),
                cv::LINE_AA);
    cv::putText(bgr, s, at, font, size * scale, c, std::max(1, int(1.5 * scale)), cv::LINE_AA);
  };
  const State& s = *src.state;
  for (std::size_t i = 0; i < hud.players.size() && i < s.fliers.size(); ++i) {
    cv::Point2d px;
    if (project(s.fliers[i].kite.x + Vec3(0, 0, 1.5), px) && px.x > 0 && px.x < w_ && px.y > 0 && px.y < h_)
      text(hud.players[i].name, cv::Point(int(px.x) + 8, int(px.y) - 8), 0.55, cv::Scalar(255, 255, 255));
  }
  char buf[160];
  int y = int(30 * scale);
  if (!hud.title.empty()) {
    text(hud.title, cv::Point(int(14 * scale), y), 0.6, cv::Scalar(255, 255, 255));
    y += int(26 * scale);
  }
  for (std::size_t i = 0; i < hud.players.size(); ++i) {
    const HudLine& l = hud.players[i];
    std::snprintf(buf, sizeof buf, "%-12s %5.0f pts  %5.1f N%s", l.name.c_str(), l.score, l.tension_n,
                  l.cut    ? "  CUT"
                  : l.down ? "  down"
                           : "");
    const Vec3 c = player_colour(static_cast<int>(i));
    cv::rectangle(bgr, cv::Rect(int(14 * scale), y - int(12 * scale), int(12 * scale), int(12 * scale)),
                  cv::Scalar(255 * c.z(), 255 * c.y(), 255 * c.x()), cv::FILLED);
    text(buf, cv::Point(int(32 * scale), y), 0.5, cv::Scalar(255, 255, 255));
    y += int(22 * scale);
  }
  if (hud.left_s >= 0)
    std::snprintf(buf, sizeof buf, "%5.1f s   %3.0f s left", hud.clock_s, hud.left_s);
  else
    std::snprintf(buf, sizeof buf, "%5.1f s", hud.clock_s);
  text(buf, cv::Point(w_ - int(250 * scale), int(30 * scale)), 0.6, cv::Scalar(255, 255, 255));
  return bgr;
}

}  // namespace kenka::render
