// The PCD reader (perception::loadPcd): any bytes, as a user's point cloud file.
#include <stdexcept>

#include "fuzz_input.hpp"
#include "scooter/perception/point_cloud.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = scooter::fuzz::writeInput("input.pcd", data, size);
  try {
    scooter::perception::loadPcd(path);
  } catch (const std::exception&) {
  }
  return 0;
}
