#pragma once
// The handlebar monitor (the paper's RViz screen, DESIGN §3 "Interface"): what the stack shows
// the user, drawn from the user's viewpoint. Stack side.

#include "scooter/perception/point_cloud.hpp"
#include "scooter/wire/camera_model.hpp"
#include "scooter/wire/types.hpp"

namespace scooter::interface {

/// The camera the monitor's view is drawn from: behind and above the seated user's head, looking
/// over the handlebars at the workspace ahead (vehicle frame).
wire::CameraModel monitorViewpoint(int width_px = 800, int height_px = 480);

/// Draws the monitor: the fused cloud (grey by height, nearest point per pixel), the laser point
/// (a red ring), each cluster's best grasp as a gripper outline (the toggle's current one thick
/// and green, labelled "k/n"; the others thin and orange), and the status line on a dark band.
wire::RgbImage drawMonitor(const wire::MonitorFrame& frame, const perception::PointCloud& cloud,
                           const wire::CameraModel& viewpoint);

}  // namespace scooter::interface
