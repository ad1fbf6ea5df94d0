# The kite studio (issue #35): designs made from pictures (`kenka kite from-image`), and tuned by
# flights of the core (`kenka kite tune`). OpenCV's headless modules read the picture, find the
# sail and write its texture.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
add_library(kenka_studio
  from_image.cpp
  kite_tune.cpp
  picture_header.cpp
  spar_rule.cpp
)
target_include_directories(kenka_studio PUBLIC ${PROJECT_SOURCE_DIR})  # "studio/from_image.hpp"
target_include_directories(kenka_studio SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(kenka_studio PUBLIC kenka_core opencv_core Threads::Threads PRIVATE opencv_imgproc opencv_imgcodecs)
# The example drawings of assets/kites/drawings/, made again by `kenka_make_drawings DIR`.
add_executable(kenka_make_drawings make_drawings.cpp)
target_include_directories(kenka_make_drawings SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(kenka_make_drawings PRIVATE opencv_core opencv_imgproc opencv_imgcodecs)
