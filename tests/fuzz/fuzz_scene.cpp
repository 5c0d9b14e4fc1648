// The scene loader's checks (twin::SceneModel::load): any bytes as a scene's MJCF, in a folder
// beside (a link to) the project's models/, so that a scene including ../models/robot.xml
// compiles and reaches our checks (the robot's parts, sensors, sites, objects).
#include <stdexcept>

#include "fuzz_input.hpp"
#include "scooter/twin/object_catalogue.hpp"
#include "scooter/twin/scene_model.hpp"
#include "scooter/wire/paths.hpp"

namespace {
std::vector<scooter::twin::ObjectSpec> objects;
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  namespace fs = std::filesystem;
  const fs::path models = scooter::fuzz::scratch() / "models";
  if (!fs::exists(models)) fs::create_symlink(scooter::wire::projectRoot() / "models", models);
  fs::create_directories(scooter::fuzz::scratch() / "scenes");
  const auto catalogue = scooter::twin::ObjectCatalogue::loadDefault();
  objects = {catalogue.get("soda_can"), catalogue.get("mug")};
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = scooter::fuzz::writeInput("scenes/scene.xml", data, size);
  try {
    scooter::twin::SceneModel::load(path,
                                    size % 2 ? objects : std::vector<scooter::twin::ObjectSpec>{});
  } catch (const std::exception&) {
  }
  return 0;
}
