#pragma once
// What a person measures with a tape when the projector, a fixed distance from a wall, shows a
// test image of w x h pixels on it (paper §5.1). On the wire: the robot's side (the twin or a
// person with a tape) measures, the stack's interface calibrates from it
// (interface::calibrateProjector).

namespace scooter::wire {

struct WallMeasurement {
  int width_px = 1920;       // w
  int height_px = 1080;      // h
  double distance_m = 0;     // Z: from the projector's centre to the wall, along its axis
  double width_m = 0;        // W: the projected image's width on the wall
  double height_m = 0;       // H: and its height
  double principal_x_m = 0;  // X: where the optical axis meets the wall, from the left edge
  double principal_y_m = 0;  // Y: and from the top edge
};

}  // namespace scooter::wire
