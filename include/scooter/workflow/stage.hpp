#pragma once
// The stages of the paper's workflow (Fig. 3) and the failure types the paper reports, so every
// attempt records the same vocabulary from the stack to the tables.

#include <chrono>
#include <optional>
#include <string>

namespace scooter::workflow {

enum class Stage {
  kAcquire,  // capture the five sensors and fuse the cloud
  kDetectLaser,
  kSegment,
  kDetectGrasps,
  kFilterGrasps,  // IK and collision filter
  kSelectGrasp,
  kPlan,
  kExecute,
};

/// The paper's failure types (Tables 1, 4, 5) plus the ones the twin can reveal.
enum class Failure {
  kNone,
  kDetectLaser,   // no laser point found
  kDetectGrasp,   // no grasp on the segment
  kIkOrPlanning,  // no collision-free IK or no plan for any grasp
  kWrongObject,   // the selected grasp is not on the target
  kExecute,       // the arm moved but the object was not retrieved (or placed)
  kSimulation,    // the physics diverged: the attempt is lost, not the run
  kCancelled,     // the user gave up (no key press, or cancel, during manual selection)
  // The twin's own failures (8.2, 8.3), never the stack's: the robot was not given its chance.
  kDriving,     // the scooter did not get to where the user meant to park, after its retries
  kNoFreeSpot,  // the target surface had no free spot the user could point at
};

/// How the grasp is chosen among the reachable ones (paper §7.1, §7.2).
enum class Selection { kAutomatic, kManual };
const char* name(Selection selection);

const char* name(Stage stage);
const char* name(Failure failure);
/// The failure type of a name as written in results; nothing if unknown.
std::optional<Failure> parseFailure(const std::string& text);

/// Wall time of the stack's own code for one stage (the "compute" clock, DESIGN.md §4).
class ComputeTimer {
 public:
  ComputeTimer() : start_(std::chrono::steady_clock::now()) {}
  double elapsed_s() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace scooter::workflow
