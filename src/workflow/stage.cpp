#include "scooter/workflow/stage.hpp"

namespace scooter::workflow {

const char* name(Stage stage) {
  switch (stage) {
    case Stage::kAcquire:
      return "acquire";
    case Stage::kDetectLaser:
      return "detect_laser";
    case Stage::kSegment:
      return "segment";
    case Stage::kDetectGrasps:
      return "detect_grasps";
    case Stage::kFilterGrasps:
      return "filter_grasps";
    case Stage::kSelectGrasp:
      return "select_grasp";
    case Stage::kPlan:
      return "plan";
    case Stage::kExecute:
      return "execute";
  }
  return "unknown";
}

const char* name(Failure failure) {
  switch (failure) {
    case Failure::kNone:
      return "none";
    case Failure::kDetectLaser:
      return "detect_laser";
    case Failure::kDetectGrasp:
      return "detect_grasp";
    case Failure::kIkOrPlanning:
      return "ik_planning";
    case Failure::kWrongObject:
      return "wrong_object";
    case Failure::kExecute:
      return "execute";
    case Failure::kSimulation:
      return "simulation";
    case Failure::kCancelled:
      return "cancelled";
    case Failure::kDriving:
      return "driving";
    case Failure::kNoFreeSpot:
      return "no_free_spot";
  }
  return "unknown";
}

const char* name(Selection selection) {
  return selection == Selection::kManual ? "manual" : "auto";
}

std::optional<Failure> parseFailure(const std::string& text) {
  for (Failure f :
       {Failure::kNone, Failure::kDetectLaser, Failure::kDetectGrasp, Failure::kIkOrPlanning,
        Failure::kWrongObject, Failure::kExecute, Failure::kSimulation, Failure::kCancelled,
        Failure::kDriving, Failure::kNoFreeSpot})
    if (text == name(f)) return f;
  return std::nullopt;
}

}  // namespace scooter::workflow
