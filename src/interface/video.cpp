#include "scooter/interface/video.hpp"

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <stdexcept>

namespace scooter::interface {

struct VideoWriter::Impl {
  cv::VideoWriter writer;
  cv::Size size;
};

VideoWriter::VideoWriter(const std::filesystem::path& path, int width_px, int height_px, double fps)
    : impl_(std::make_unique<Impl>()) {
  if (width_px < 2 || height_px < 2 || !(fps > 0))
    throw std::invalid_argument(path.string() +
                                ": a video needs a size of at least 2 x 2 and fps > 0");
  impl_->size = cv::Size(width_px, height_px);
  impl_->writer.open(path.string(), cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps, impl_->size);
  if (!impl_->writer.isOpened())
    throw std::runtime_error(path.string() +
                             ": OpenCV cannot write an MP4 video there (no FFmpeg backend, or the "
                             "folder is not writable)");
}

VideoWriter::~VideoWriter() = default;

void VideoWriter::add(const wire::RgbImage& frame) {
  if (frame.data.size() != static_cast<std::size_t>(frame.width_px) * frame.height_px * 3) return;
  cv::Mat rgb(frame.height_px, frame.width_px, CV_8UC3,
              const_cast<std::uint8_t*>(frame.data.data())),
      bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  if (bgr.size() != impl_->size) cv::resize(bgr, bgr, impl_->size);
  impl_->writer.write(bgr);
  ++frames_;
}

}  // namespace scooter::interface
