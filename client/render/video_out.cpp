#include "client/render/video_out.hpp"

#include <cstdio>
#include <opencv2/imgcodecs.hpp>

#include "client/render/egl_context.hpp"

namespace kenka::render {

VideoOut::VideoOut(const std::string& path, double fps, cv::Size size) : path_(path), size_(size) {
  const auto dot = path.rfind('.');
  const std::string ext = dot == std::string::npos ? "" : path.substr(dot);
  part_ = (dot == std::string::npos ? path : path.substr(0, dot)) + ".part" + ext;
  std::vector<std::pair<const char*, int>> tries;
  if (ext == ".mp4" || ext == ".mov" || ext == ".mkv") {
    tries = {{"avc1 (H.264)", cv::VideoWriter::fourcc('a', 'v', 'c', '1')},
             {"mp4v (MPEG-4 part 2)", cv::VideoWriter::fourcc('m', 'p', '4', 'v')}};
  } else if (ext == ".avi") {
    tries = {{"MJPG (Motion JPEG)", cv::VideoWriter::fourcc('M', 'J', 'P', 'G')}};
  } else {
    throw RenderError("video " + path + ": the name must end in .mp4 (H.264) or .avi (Motion JPEG)");
  }
  for (const auto& [name, fourcc] : tries) {
    if (writer_.open(part_, cv::CAP_FFMPEG, fourcc, fps, size_, true)) {
      codec_ = name;
      return;
    }
  }
  std::remove(part_.c_str());
  throw RenderError("video " + path +
                    ": OpenCV could not open a writer for it (is its FFmpeg backend there, "
                    "libopencv-videoio with libavcodec?)");
}

VideoOut::~VideoOut() {
  if (!closed_) {
    writer_.release();
    std::remove(part_.c_str());
  }
}

void VideoOut::write(const cv::Mat& bgr) {
  if (bgr.size() != size_) throw RenderError("a frame of the wrong size for the video");
  writer_.write(bgr);
  ++frames_;
}

void VideoOut::close() {
  if (closed_) return;
  writer_.release();
  closed_ = true;
  if (std::rename(part_.c_str(), path_.c_str()) != 0) {
    std::remove(part_.c_str());
    throw RenderError("video " + path_ + ": cannot move it into place");
  }
}

std::vector<unsigned char> jpeg(const cv::Mat& bgr, int quality) {
  std::vector<unsigned char> out;
  cv::imencode(".jpg", bgr, out, {cv::IMWRITE_JPEG_QUALITY, quality});
  return out;
}

}  // namespace kenka::render
