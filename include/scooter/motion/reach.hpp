#pragma once
// The arm's reach as its URDF gives it: for a surface of a given height at a given distance ahead
// of the arm's base, whether the 2F-85's tcp can stand 10 cm above it with the hand top-down,
// horizontal (pointing forward) or tilted 45 degrees down — with the grasp filter's own test (a
// collision-free IK solution for the pose and its pre-grasp, against the scooter's body, the arm
// itself and the surface). The table behind models/README.md's derivation of the arm's mount
// (`scooter-twin reach`); it reads no simulator.

#include <string>
#include <vector>

#include "scooter/motion/grasp_selection.hpp"
#include "scooter/motion/kinematics.hpp"

namespace scooter::motion {

enum class HandOrientation { kTopDown, kHorizontal, kTilted45 };
const char* name(HandOrientation o);

struct ReachQuery {
  std::vector<double> heights_m = {0.0, 0.31, 0.46, 0.69, 0.73, 0.87, 1.00, 1.08};
  std::vector<double> ahead_m = {0.20, 0.30, 0.40, 0.50, 0.60, 0.70, 0.80, 0.90};
  std::vector<HandOrientation> orientations = {
      HandOrientation::kTopDown, HandOrientation::kTilted45, HandOrientation::kHorizontal};
  double tcp_above_m = 0.10;      // the tcp this far above the surface
  double edge_margin_m = 0.03;    // the surface's front edge this far ahead of the scooter's
                                  //   front-most part (where the user parks, twin::clearStandoff)
  double top_thickness_m = 0.04;  // the surface as an obstacle: a top this thick from its edge
  int rotations = 8;              // hand turns about the approach tried, evenly over 180 degrees
};

/// One cell: how many of the hand's turns about its approach pass the filter.
struct ReachCell {
  double height_m = 0, ahead_m = 0;
  HandOrientation orientation = HandOrientation::kTopDown;
  int reachable = 0;       // of ReachQuery::rotations
  bool over_edge = false;  // ahead of the base by less than the surface's edge: not a spot on it
  std::string reason;      // the filter's reason for the first turn turned down, if any
};

struct ReachTable {
  double base_height_m = 0;  // the arm's base_link above the floor
  double edge_ahead_m = 0;   // the surface's front edge ahead of the base's axis
  int rotations = 0;
  std::vector<ReachCell> cells;  // heights x ahead x orientations, in the query's order
};

/// The tcp pose asked for at a cell (vehicle frame; `turn_rad` about the approach).
Eigen::Isometry3d reachPose(const Kinematics& kinematics, double height_m, double ahead_m,
                            HandOrientation orientation, double turn_rad, double tcp_above_m);

/// Computes the table. The arm's start configuration (for the IK's nearest branch and the self
/// filter) is wire::armHome_rad().
ReachTable reachTable(const Kinematics& kinematics, const ReachQuery& query = {},
                      const SelectionParams& selection = {});

/// The highest the tcp of a top-down hand `ahead_m` ahead of the base's axis stands (m above
/// the floor) with a turn that passes the filter: the table's top-down column at that distance,
/// scanned down from a 1.5 m surface in 5 cm steps to the first reached, then up by 1 cm (so at
/// most 1.6 m: a reach beyond is capped). NaN if no surface from 0.3 m up is reached, or if
/// `ahead_m` is over the scooter (before the surface's front edge).
double topDownReach_m(const Kinematics& kinematics, double ahead_m,
                      const SelectionParams& selection = {});

/// Markdown: one table per orientation, rows the heights, columns the distances ahead; each
/// cell "n/N" turns reachable ("-" over the scooter, not the surface).
std::string markdown(const ReachTable& table, const ReachQuery& query);

/// Markdown: each cell on the surface with a turn turned down, and the filter's first reason.
std::string blockedReasons(const ReachTable& table);

}  // namespace scooter::motion
