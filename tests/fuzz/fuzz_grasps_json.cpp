// An external detector's answer (grasp_io.hpp's schema): any bytes as its {out} file's text.
#include <stdexcept>
#include <string>

#include "scooter/grasping/grasp_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    scooter::grasping::fromJson(std::string(reinterpret_cast<const char*>(data), size), "fuzz");
  } catch (const std::exception&) {
  }
  return 0;
}
