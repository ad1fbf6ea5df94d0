// A video file decoded with OpenCV's VideoCapture, a second reader of what VideoOut wrote: how
// many frames decode, their size, and how much the last differs from the first (the mean L1
// difference a pixel, over the three channels). Shared by the render tests and the network
// tests' reader (tests/net/mjpeg_reader.cpp).
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <string>

namespace kenka::test {

struct DecodedVideo {
  int frames = 0;
  cv::Size size;
  double first_last_diff = 0.0;
};

inline DecodedVideo decode_video(const std::string& path) {
  DecodedVideo d;
  cv::VideoCapture cap(path);
  cv::Mat f, first, last;
  while (cap.read(f)) {
    if (d.frames == 0) first = f.clone();
    last = f.clone();
    ++d.frames;
  }
  if (d.frames > 0) {
    d.size = first.size();
    d.first_last_diff = cv::norm(first, last, cv::NORM_L1) / static_cast<double>(first.total());
  }
  return d;
}

}  // namespace kenka::test
