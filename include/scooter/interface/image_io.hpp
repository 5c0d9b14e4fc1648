#pragma once
// Images for people: PNG files of the wire's buffers, a colour-mapped depth image.

#include <filesystem>

#include "scooter/wire/image.hpp"

namespace scooter::interface {

/// Writes a grey image as PNG. Throws std::runtime_error naming the file on failure.
void writePng(const std::filesystem::path& path, const wire::GrayImage& image);
void writePng(const std::filesystem::path& path, const wire::RgbImage& image);
/// Colour-maps depth (turbo: near red, far blue) over [near_m, far_m]; no data (0) is black.
wire::RgbImage colorizeDepth(const wire::DepthImage& depth, double near_m = 0.4, double far_m = 3.5);

}  // namespace scooter::interface
