// The object catalogue: any bytes as catalogue.yaml, in a folder that holds (links to) the
// project's object files, so entries naming them reach the checks against their MJCF.
#include <stdexcept>

#include "fuzz_input.hpp"
#include "scooter/twin/object_catalogue.hpp"
#include "scooter/wire/paths.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  namespace fs = std::filesystem;
  for (const auto& entry :
       fs::directory_iterator(scooter::wire::projectRoot() / "models" / "objects"))
    if (entry.path().extension() == ".xml") {
      const fs::path link = scooter::fuzz::scratch() / entry.path().filename();
      if (!fs::exists(link)) fs::create_symlink(entry.path(), link);
    }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = scooter::fuzz::writeInput("catalogue.yaml", data, size);
  try {
    scooter::twin::ObjectCatalogue::load(path);
  } catch (const std::exception&) {
  }
  return 0;
}
