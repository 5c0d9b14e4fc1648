// The handlebar monitor: the cloud from the user's viewpoint, the laser ring, the
// grasp clusters with the toggle's current one, the status line. Label: quick.

#include "scooter/interface/monitor.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "scooter/interface/image_io.hpp"

namespace scooter::interface {
namespace {

TEST(Monitor, DrawsTheCloudTheLaserTheClustersAndTheStatus) {
  perception::PointCloud table;  // a 46 cm table top ahead of the scooter
  for (double x = -0.5; x <= 0.5; x += 0.005)
    for (double y = 0.8; y <= 1.4; y += 0.005) table.points_V.emplace_back(x, y, 0.46);
  wire::MonitorFrame frame;
  frame.status = "grasp 2 of 2: next / previous, confirm";
  frame.laser_V = Eigen::Vector3d(0.0, 1.1, 0.5);
  for (double x : {-0.15, 0.15}) {
    wire::MonitorGrasp g;
    g.X_VTcp.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;  // approach straight down
    g.X_VTcp.translation() = Eigen::Vector3d(x, 1.1, 0.52);
    g.width_m = 0.06;
    frame.clusters.push_back(g);
  }
  frame.current = 1;
  const wire::CameraModel view = monitorViewpoint();
  const wire::RgbImage image = drawMonitor(frame, table, view);
  ASSERT_EQ(image.width_px, 800);
  ASSERT_EQ(image.height_px, 480);
  writePng(std::filesystem::path(testing::TempDir()) / "monitor.png", image);
  auto at = [&](int u, int v) {
    return image.data.data() + 3 * (static_cast<std::size_t>(v) * image.width_px + u);
  };
  int grey = 0, green = 0, orange = 0, red = 0, white_top = 0;
  for (int v = 0; v < image.height_px; ++v)
    for (int u = 0; u < image.width_px; ++u) {
      const std::uint8_t* c = at(u, v);
      if (c[0] == c[1] && c[1] == c[2] && c[0] > 50 && v > 30) ++grey;
      if (c[1] > 180 && c[0] < 120 && c[2] < 120) ++green;
      if (c[0] > 200 && c[1] > 100 && c[1] < 200 && c[2] < 90) ++orange;
      if (c[0] > 200 && c[1] < 90 && c[2] < 90) ++red;
      if (v < 30 && c[0] > 200 && c[1] > 200 && c[2] > 200) ++white_top;
    }
  EXPECT_GT(grey, 800 * 480 / 40);  // the table (a 5 mm grid of points) fills a part of the view
  EXPECT_GT(green, 50);             // the current cluster, thick
  EXPECT_GT(orange, 10);            // the other one, thin
  EXPECT_GT(red, 10);               // the laser ring
  EXPECT_GT(white_top, 50);         // the status text
  // The laser ring sits where the laser point projects.
  const auto p = view.projectFromVehicle(*frame.laser_V);
  ASSERT_TRUE(p);
  int ring = 0;
  for (int dv = -9; dv <= 9; ++dv)
    for (int du = -9; du <= 9; ++du) {
      const std::uint8_t* c = at(static_cast<int>(p->x()) + du, static_cast<int>(p->y()) + dv);
      ring += c[0] > 200 && c[1] < 90 && c[2] < 90;
    }
  EXPECT_GT(ring, 10);
}

}  // namespace
}  // namespace scooter::interface
