#pragma once
// An MP4 file of frames (OpenCV's writer, MPEG-4 part 2), for people watching an attempt.

#include <filesystem>
#include <memory>

#include "scooter/wire/image.hpp"

namespace scooter::interface {

class VideoWriter {
 public:
  /// Opens `path` for frames of width x height at `fps`. Throws std::runtime_error naming the
  /// file if OpenCV cannot write it.
  VideoWriter(const std::filesystem::path& path, int width_px, int height_px, double fps);
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;
  /// Adds a frame (resized if it is not width x height).
  void add(const wire::RgbImage& frame);
  int frames() const { return frames_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int frames_ = 0;
};

}  // namespace scooter::interface
