// An OpenGL 3.3 core context with no window and no display: EGL's surfaceless platform (Mesa's
// llvmpipe on a machine without a GPU, the vendor's EGL where there is one). Rendering goes to
// a framebuffer object; one context per thread that renders.
#pragma once

#include <stdexcept>
#include <string>

namespace kenka::render {

class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class EglContext {
 public:
  // Throws RenderError naming the EGL call that failed and its error code.
  EglContext();
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;
  // Makes the context current on the calling thread.
  void make_current();
  // "OpenGL 4.5 (Core Profile) Mesa 22.3.6, llvmpipe (LLVM 15.0.6, 256 bits)"
  const std::string& description() const { return description_; }

 private:
  void* display_ = nullptr;
  void* context_ = nullptr;
  std::string description_;
};

}  // namespace kenka::render
