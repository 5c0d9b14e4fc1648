#pragma once
// The `motion:` section of the stack's parameter file (params/stack.yaml): the collision world,
// the grasp selection (DESIGN §3's Wd, Wmin, Wmax, Jm, l, th) and the planner.

#include <filesystem>

#include "scooter/motion/collision_world.hpp"
#include "scooter/motion/grasp_selection.hpp"
#include "scooter/motion/planner.hpp"

namespace scooter::motion {

struct MotionParams {
  CollisionWorldParams collision;
  SelectionParams selection;
  PlannerParams planner;
};

/// Throws std::invalid_argument naming the field for a value that breaks its rule.
void validate(const SelectionParams& p);

/// Reads the `motion:` section; keys left out keep their defaults; unknown keys, wrong types and
/// broken rules are errors with the file and line.
MotionParams loadMotionParams(const std::filesystem::path& yaml_path);

}  // namespace scooter::motion
