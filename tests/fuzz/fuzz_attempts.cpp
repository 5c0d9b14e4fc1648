// The attempts reader (report, regress, merge, --resume): any bytes as attempts.jsonl, read whole
// and, when it reads, written back and read again (a line printed must read back the same).
#include <cstdlib>
#include <stdexcept>

#include "fuzz_input.hpp"
#include "scooter/experiment/attempt_line.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = scooter::fuzz::writeInput("attempts.jsonl", data, size);
  std::vector<scooter::experiment::AttemptLine> lines;
  try {
    lines = scooter::experiment::readAttempts(path);
  } catch (const std::exception&) {
    return 0;
  }
  for (const auto& line : lines) {
    const std::string text = scooter::experiment::formatLine(line);
    if (scooter::experiment::formatLine(scooter::experiment::parseLine(text, path, 1)) != text)
      std::abort();  // a line that does not survive its own round trip
  }
  return 0;
}
