#pragma once
// Test utility: a room with one nightstand of a given top, written as MJCF beside the tests'
// files (a scene whose surface may be too small for a protocol's objects).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "scooter/wire/paths.hpp"

namespace scooter::testing_scenes {

/// A room with one nightstand `width_m` x `depth_m` (its top at `height_m`, 54 cm unless told,
/// its front edge 86 cm ahead of the start; a top on one leg, or with `solid` a cabinet: one box
/// from the floor up), written beside the tests' files as `name`.xml (MuJoCo includes relative
/// paths only, so the robot's include is made relative to there).
inline std::filesystem::path nightstandScene(const std::string& name, double width_m,
                                             double depth_m, double height_m = 0.54,
                                             bool solid = false) {
  std::string text = R"(<mujoco model="nightstand">
  <include file="MODELS/robot.xml"/>
  <worldbody>
    <geom name="floor" type="plane" size="0 0 0.05"/>
    <light name="sun" directional="true" pos="0 0 3" dir="0 0 -1"/>
    <site name="start_point" type="cylinder" group="5" pos="0 0 0" size="0.05 0.001"/>
    <body name="nightstand" pos="0 Y 0">
      BODY
    </body>
    <site name="surface_nightstand" type="box" group="5" pos="0 Y TOP" size="HX HY 0.001"/>
  </worldbody>
</mujoco>
)";
  auto put = [&](const std::string& key, const std::string& value) {
    for (std::size_t at; (at = text.find(key)) != std::string::npos;)
      text.replace(at, key.size(), value);
  };
  const std::string top = std::to_string(height_m), board = std::to_string(height_m - 0.01),
                    leg = std::to_string(0.5 * (height_m - 0.02));
  put("BODY", solid ? "<geom name=\"nightstand_box\" type=\"box\" pos=\"0 0 " +
                          std::to_string(0.5 * height_m) + "\" size=\"HX HY " +
                          std::to_string(0.5 * height_m) + "\"/>"
                    : "<geom name=\"nightstand_top\" type=\"box\" pos=\"0 0 " + board +
                          "\" size=\"HX HY 0.01\"/>\n      <geom name=\"nightstand_leg\" "
                          "type=\"box\" pos=\"0 0 " +
                          leg + "\" size=\"0.03 0.03 " + leg + "\"/>");
  put("TOP", top);
  const std::filesystem::path dir = std::filesystem::path(testing::TempDir());
  put("MODELS", std::filesystem::relative(wire::projectRoot() / "models", dir).string());
  put("HX", std::to_string(0.5 * width_m));
  put("HY", std::to_string(0.5 * depth_m));
  put("Y", std::to_string(0.86 + 0.5 * depth_m));
  const std::filesystem::path path = dir / (name + ".xml");
  std::ofstream(path) << text;
  return path;
}

}  // namespace scooter::testing_scenes
