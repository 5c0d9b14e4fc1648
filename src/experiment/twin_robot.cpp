#include "scooter/experiment/twin_robot.hpp"

namespace scooter::experiment {

TwinRobot::TwinRobot(twin::World& world, twin::Renderer& renderer, twin::SensorRigOptions rig,
                     TwinRobotParams params)
    : world_(world), renderer_(renderer), rig_(world.scene(), rig), params_(params) {}

std::vector<wire::SensorFrame> TwinRobot::captureSensors() {
  std::vector<wire::SensorFrame> frames;
  for (int i = 0; i < rig_.sensorCount(); ++i) {
    // The previous sensor's projector off, this one's on: the robot waits, the world goes on.
    world_.stepFor(params_.sensor_switch_s);
    frames.push_back(rig_.captureOne(world_, renderer_, i));
  }
  return frames;
}

}  // namespace scooter::experiment
