#pragma once
// Plain image buffers passed between the twin and the stack. Row-major, row 0 at the top.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace scooter::wire {

/// A width x height image of one channel, row-major, row 0 at the top of the picture.
template <typename T>
struct Image {
  int width_px = 0;
  int height_px = 0;
  std::vector<T> data;  // (height_px x width_px)

  Image() = default;
  Image(int width, int height, T fill = T{})
      : width_px(width), height_px(height), data(static_cast<size_t>(width) * height, fill) {
    if (width < 0 || height < 0)
      throw std::invalid_argument("[wire::Image] size " + std::to_string(width) + "x" +
                                  std::to_string(height) + " must be non-negative");
  }
  bool empty() const { return data.empty(); }
  T& at(int u, int v) { return data[static_cast<size_t>(v) * width_px + u]; }
  const T& at(int u, int v) const { return data[static_cast<size_t>(v) * width_px + u]; }
  bool contains(int u, int v) const { return u >= 0 && v >= 0 && u < width_px && v < height_px; }
};

/// Metric depth along the optical axis in metres; 0 means "no data".
using DepthImage = Image<float>;
/// Infrared intensity, 0..255 (8-bit like the Structure sensor's IR stream after scaling).
using IrImage = Image<std::uint8_t>;
/// Grey image (e.g. the projector's DSAR image: 255 lit, 0 dark).
using GrayImage = Image<std::uint8_t>;

/// An RGB image, 3 bytes per pixel, row-major, row 0 at the top.
struct RgbImage {
  int width_px = 0;
  int height_px = 0;
  std::vector<std::uint8_t> data;  // (height_px x width_px x 3)
};

}  // namespace scooter::wire
