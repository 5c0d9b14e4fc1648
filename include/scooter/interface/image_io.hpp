#pragma once
// Images for people: PNG files of the wire's buffers, a colour-mapped depth image.

#include <Eigen/Core>
#include <filesystem>
#include <vector>

#include "scooter/wire/image.hpp"

namespace scooter::interface {

/// Writes a grey image as PNG. Throws std::runtime_error naming the file on failure.
void writePng(const std::filesystem::path& path, const wire::GrayImage& image);
void writePng(const std::filesystem::path& path, const wire::RgbImage& image);
/// Colour-maps depth (turbo: near red, far blue) over [near_m, far_m]; no data (0) is black.
wire::RgbImage colorizeDepth(const wire::DepthImage& depth, double near_m = 0.4,
                             double far_m = 3.5);

/// An IR image in grey with marks: green circles at `accepted` pixels, red at `rejected`.
wire::RgbImage markSpots(const wire::IrImage& ir, const std::vector<Eigen::Vector2d>& accepted,
                         const std::vector<Eigen::Vector2d>& rejected);

}  // namespace scooter::interface
