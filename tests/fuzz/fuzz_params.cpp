// The stack's parameter file: any bytes, read by the stack's loader as `run` reads it.
#include <stdexcept>

#include "fuzz_input.hpp"
#include "scooter/workflow/params.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = scooter::fuzz::writeInput("stack.yaml", data, size);
  try {
    scooter::workflow::loadWorkflowParams(path);
  } catch (const std::exception&) {
  }
  return 0;
}
