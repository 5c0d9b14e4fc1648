#include "scooter/motion/reach.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "scooter/motion/collision_world.hpp"
#include "scooter/motion/ur5_ik.hpp"

namespace scooter::motion {

namespace {

Eigen::Vector3d approachOf(HandOrientation o) {
  switch (o) {
    case HandOrientation::kTopDown:
      return -Eigen::Vector3d::UnitZ();
    case HandOrientation::kHorizontal:
      return Eigen::Vector3d::UnitY();
    case HandOrientation::kTilted45:
      return Eigen::Vector3d(0, 1, -1).normalized();
  }
  return -Eigen::Vector3d::UnitZ();
}

/// The front-most point of the scooter's body (the URDF's root link), y in V.
double scooterFront_m(const Kinematics& kinematics) {
  double front = -std::numeric_limits<double>::infinity();
  for (const CollisionShape& s : kinematics.collisionShapes()) {
    if (s.link != kinematics.rootLink()) continue;
    Eigen::Vector3d half;
    if (s.type == CollisionShape::Type::kBox)
      half = s.size / 2;
    else if (s.type == CollisionShape::Type::kCylinder)
      half = Eigen::Vector3d(s.size.x(), s.size.x(), s.size.y() / 2);
    else
      half = Eigen::Vector3d::Constant(s.size.x());
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d corner(c & 1 ? half.x() : -half.x(), c & 2 ? half.y() : -half.y(),
                                   c & 4 ? half.z() : -half.z());
      front = std::max(front, (s.X_LS * corner).y());
    }
  }
  return front;
}

/// The surface as the sensors would see it: its top (1 cm grid) from the front edge 0.9 m back
/// and 0.7 m to each side of the base, and its front face `thickness` deep.
perception::PointCloud surfaceCloud(double height_m, double edge_y_m, double base_x_m,
                                    double thickness_m) {
  perception::PointCloud cloud;
  const double step = 0.01;
  for (double x = base_x_m - 0.7; x <= base_x_m + 0.7 + 1e-9; x += step) {
    for (double y = edge_y_m; y <= edge_y_m + 0.9 + 1e-9; y += step)
      cloud.points_V.emplace_back(x, y, height_m);
    for (double z = height_m - thickness_m; z < height_m; z += step)
      cloud.points_V.emplace_back(x, edge_y_m, z);
  }
  return cloud;
}

}  // namespace

const char* name(HandOrientation o) {
  switch (o) {
    case HandOrientation::kTopDown:
      return "top-down";
    case HandOrientation::kHorizontal:
      return "horizontal";
    case HandOrientation::kTilted45:
      return "45 deg";
  }
  return "?";
}

namespace {

/// The hand at a cell, as the grasp filter takes it.
grasping::Grasp reachGrasp(const Eigen::Vector3d& base_V, double height_m, double ahead_m,
                           HandOrientation orientation, double turn_rad, double tcp_above_m) {
  const Eigen::Vector3d a = approachOf(orientation);
  const Eigen::Vector3d u1 = Eigen::Vector3d::UnitX();  // every approach here is normal to x
  const Eigen::Vector3d u2 = a.cross(u1).normalized();
  grasping::Grasp g;
  g.X_VG =
      grasping::handFrame(Eigen::Vector3d(base_V.x(), base_V.y() + ahead_m, height_m + tcp_above_m),
                          a, std::cos(turn_rad) * u1 + std::sin(turn_rad) * u2);
  return g;
}

}  // namespace

Eigen::Isometry3d reachPose(const Kinematics& kinematics, double height_m, double ahead_m,
                            HandOrientation orientation, double turn_rad, double tcp_above_m) {
  const Eigen::Vector3d base = kinematics.linkPose("base_link", wire::armHome_rad()).translation();
  return tcpPose(reachGrasp(base, height_m, ahead_m, orientation, turn_rad, tcp_above_m));
}

ReachTable reachTable(const Kinematics& kinematics, const ReachQuery& query,
                      const SelectionParams& selection) {
  const Ur5Ik ik(kinematics);
  const wire::ArmVector q_home = wire::armHome_rad();
  const Eigen::Vector3d base = kinematics.linkPose("base_link", q_home).translation();
  ReachTable table;
  table.base_height_m = base.z();
  table.rotations = query.rotations;
  table.edge_ahead_m = scooterFront_m(kinematics) + query.edge_margin_m - base.y();
  for (double h : query.heights_m) {
    const perception::PointCloud top =
        surfaceCloud(h, base.y() + table.edge_ahead_m, base.x(), query.top_thickness_m);
    const CollisionWorld world(kinematics, {&top, q_home});
    for (double d : query.ahead_m) {
      for (HandOrientation o : query.orientations) {
        ReachCell cell;
        cell.height_m = h;
        cell.ahead_m = d;
        cell.orientation = o;
        cell.over_edge = d < table.edge_ahead_m;
        std::vector<grasping::Grasp> grasps;
        for (int k = 0; k < query.rotations; ++k)
          grasps.push_back(
              reachGrasp(base, h, d, o, M_PI * k / query.rotations, query.tcp_above_m));
        std::vector<RejectedGrasp> rejected;
        cell.reachable =
            static_cast<int>(filterGrasps(grasps, ik, world, q_home, selection, &rejected).size());
        if (!rejected.empty()) cell.reason = rejected.front().reason;
        table.cells.push_back(cell);
      }
    }
  }
  return table;
}

double topDownReach_m(const Kinematics& kinematics, double ahead_m,
                      const SelectionParams& selection) {
  ReachQuery query;
  query.ahead_m = {ahead_m};
  query.orientations = {HandOrientation::kTopDown};
  const auto reached = [&](int cm) {
    query.heights_m = {cm / 100.0};
    const ReachCell cell = reachTable(kinematics, query, selection).cells.front();
    return cell.reachable > 0 && !cell.over_edge;
  };
  // Down from 1.5 m in 5 cm steps to the first surface reached, then up again by 1 cm.
  for (int cm = 150; cm >= 30; cm -= 5) {
    if (!reached(cm)) continue;
    while (cm < 150 && reached(cm + 1)) ++cm;
    return cm / 100.0 + query.tcp_above_m;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

std::string markdown(const ReachTable& table, const ReachQuery& query) {
  std::ostringstream out;
  char line[512];
  std::snprintf(line, sizeof line,
                "The arm's base_link %.3f m above the floor; a surface's front edge %.2f m ahead "
                "of the base's axis. Each cell: of %d turns of the hand about its approach, how "
                "many have a collision-free IK solution at the pose and its pre-grasp (tcp %.0f cm "
                "above the surface); \"-\": not on the surface (over the scooter).\n",
                table.base_height_m, table.edge_ahead_m, table.rotations, 100 * query.tcp_above_m);
  out << line;
  for (HandOrientation o : query.orientations) {
    out << "\n**" << name(o) << "** (rows: surface height, columns: distance ahead of the base)\n\n"
        << "| height |";
    for (double d : query.ahead_m) {
      std::snprintf(line, sizeof line, " %.2f m |", d);
      out << line;
    }
    out << "\n|---|";
    for (std::size_t i = 0; i < query.ahead_m.size(); ++i) out << "---|";
    out << "\n";
    for (double h : query.heights_m) {
      std::snprintf(line, sizeof line, "| %.2f m |", h);
      out << line;
      for (double d : query.ahead_m)
        for (const ReachCell& c : table.cells)
          if (c.height_m == h && c.ahead_m == d && c.orientation == o) {
            if (c.over_edge)
              out << " - |";
            else
              out << " " << c.reachable << "/" << table.rotations << " |";
          }
      out << "\n";
    }
  }
  return out.str();
}

std::string blockedReasons(const ReachTable& table) {
  std::ostringstream out;
  out << "\n| height | ahead | hand | reachable | first reason turned down "
         "|\n|---|---|---|---|---|\n";
  char line[256];
  for (const ReachCell& c : table.cells) {
    if (c.over_edge || c.reachable == table.rotations) continue;
    std::snprintf(line, sizeof line, "| %.2f m | %.2f m | %s | %d/%d | %s |\n", c.height_m,
                  c.ahead_m, name(c.orientation), c.reachable, table.rotations, c.reason.c_str());
    out << line;
  }
  return out.str();
}

}  // namespace scooter::motion
