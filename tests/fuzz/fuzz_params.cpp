// The stack's parameter file: any bytes, read by the three sections' loaders as `run` reads it.
#include <stdexcept>

#include "fuzz_input.hpp"
#include "scooter/grasping/grasp_detector.hpp"
#include "scooter/motion/params.hpp"
#include "scooter/perception/perception.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = scooter::fuzz::writeInput("stack.yaml", data, size);
  try {
    scooter::perception::loadPerceptionParams(path);
    scooter::grasping::loadDetectorParams(path);
    scooter::motion::loadMotionParams(path);
  } catch (const std::exception&) {
  }
  return 0;
}
