// Frames to files through OpenCV: H.264 in .mp4 (avc1, or MPEG-4 part 2 where the codec is
// missing), Motion JPEG in .avi; written to a temporary beside the file and renamed into place
// when closed, so that a reader never sees half a video and a failed render leaves nothing.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

namespace kenka::render {

class VideoOut {
 public:
  // Throws RenderError when the container is unknown or no codec opens.
  VideoOut(const std::string& path, double fps, cv::Size size);
  ~VideoOut();  // an unclosed video is removed
  VideoOut(const VideoOut&) = delete;
  VideoOut& operator=(const VideoOut&) = delete;
  void write(const cv::Mat& bgr);
  // Finishes the file and renames it into place.
  void close();
  const std::string& codec() const { return codec_; }
  long frames() const { return frames_; }

 private:
  std::string path_, part_, codec_;
  cv::VideoWriter writer_;
  cv::Size size_;
  long frames_ = 0;
  bool closed_ = false;
};

// One frame as JPEG (for the MJPEG stream), quality 0-100.
std::vector<unsigned char> jpeg(const cv::Mat& bgr, int quality = 80);

}  // namespace kenka::render
