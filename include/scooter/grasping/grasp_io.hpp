#pragma once
// Grasps as JSON: what `detect-grasps` writes and what an external detector must return.
//
// {"frame": "vehicle", "grasps": [{"position": [x, y, z], "approach": [..], "closing": [..],
//   "axis": [..], "width_m": w, "score": s, "bottom": [..], "closing_points": n}, ...]}
// position is the tcp (midway between the pads); approach, closing and axis are unit vectors
// (the hand frame's x, y, z); score is in [0, 1], best first.

#include <filesystem>
#include <string>
#include <vector>

#include "scooter/grasping/grasp.hpp"

namespace scooter::grasping {

std::string toJson(const std::vector<Grasp>& grasps, const std::string& frame = "vehicle");
void writeJson(const std::filesystem::path& path, const std::vector<Grasp>& grasps,
               const std::string& frame = "vehicle");
/// Parses grasps; throws std::runtime_error naming `source`, the grasp index and the field for
/// malformed input (missing field, wrong length, non-unit or non-orthogonal axes, score outside
/// [0, 1]).
std::vector<Grasp> fromJson(const std::string& text, const std::string& source);

}  // namespace scooter::grasping
