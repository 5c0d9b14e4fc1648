#pragma once
// The projector the user watches instead of a screen (DESIGN §2 "Projector", §3 "Interface"):
// its calibration the paper's way, and the DSAR image that lights what the robot is about to
// grasp (or the spot it will place on). Stack side: it knows the projector only by its
// calibration.

#include <Eigen/Geometry>

#include "scooter/perception/point_cloud.hpp"
#include "scooter/wire/camera_model.hpp"
#include "scooter/wire/types.hpp"
#include "scooter/wire/wall_measurement.hpp"

namespace scooter::interface {

/// f = w·Z/W (and h·Z/H), cx = w·X/W, cy = h·Y/H. Throws std::invalid_argument naming the field
/// when a measurement is not positive or the principal point lies outside the image.
wire::Intrinsics calibrateProjector(const wire::WallMeasurement& m);

/// The DSAR image: the projector seen as a camera (its intrinsics and pose); white where a point
/// of `points_V` lands, closed over gaps of `close_px` and its holes filled (a clean region),
/// black elsewhere.
wire::ProjectorImage dsarImage(const wire::CameraModel& projector,
                               const perception::PointCloud& points_V, int close_px = 15);

/// The DSAR image of a place spot: a disc of `radius_m` on the surface (horizontal) around spot_V.
wire::ProjectorImage dsarSpot(const wire::CameraModel& projector, const Eigen::Vector3d& spot_V,
                              double radius_m = 0.04);

}  // namespace scooter::interface
