# Off-screen rendering (issue #7): EGL's surfaceless platform, OpenGL 3.3 core, OpenCV for the
# HUD's text, JPEG and video.
set(OpenGL_GL_PREFERENCE GLVND)
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)
add_library(kenka_render
  camera.cpp
  egl_context.cpp
  renderer.cpp
  replay_render.cpp
  scene.cpp
  video_out.cpp
  wind_streaks.cpp
)
target_include_directories(kenka_render PUBLIC ${PROJECT_SOURCE_DIR})  # "client/render/renderer.hpp"
target_include_directories(kenka_render SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(kenka_render PUBLIC kenka_core OpenGL::EGL OpenGL::OpenGL opencv_core opencv_imgproc
  opencv_imgcodecs opencv_videoio)
