#pragma once
// The paper's published results (its Tables 1-7, DESIGN §4), typed once, as data: every table,
// CSV and chart `report` writes reads its paper column from here.

#include <array>
#include <optional>
#include <string>

namespace scooter::experiment::paper {

/// A published count: `successes` of `trials` (a failure type's count, for failure rates).
struct Count {
  int successes = 0, trials = 0;
  double value() const { return static_cast<double>(successes) / trials; }
  /// As the paper prints it: "92.3% (96/104)".
  std::string text() const;
};

/// A timing table's paper column, seconds: acquire, laser detection, grasp detection, grasp
/// filter, planning, execution, attempt (successful); negative: the paper has no such row.
using StageSeconds = std::array<double, 7>;

// Table 1 (8.1, isolation).
inline constexpr Count kIsolationDetect{96, 104};
inline constexpr Count kIsolationGrasp{90, 96};
// Table 2 (8.1 timing).
inline constexpr StageSeconds kIsolationTiming{8.0, 5.8, 7.4, 1.6, 2.4, 24.2, 51.7};

// Table 3 (8.2, grasping in situ): Task SR and failure types.
inline constexpr Count kInsituTask{48, 50};
inline constexpr Count kInsituLaser{7, 68};
inline constexpr Count kInsituPlan{6, 58};
inline constexpr Count kInsituWrongObject{3, 68};
inline constexpr Count kInsituExecute{2, 50};
// Table 4 (8.2 timing), with driving per task and the system's task total.
inline constexpr StageSeconds kInsituTiming{8.6, 6.0, 4.7, 1.6, 2.9, 24.3, 50.7};
inline constexpr double kInsituDriving_s = 11.4;
inline constexpr double kInsituTaskTotal_s = 57.7;  // the system's (69.0 s with the user's)

// Table 5 (8.3, pick-and-place in situ).
inline constexpr Count kPnpTask{81, 84};
inline constexpr Count kPnpGraspLaser{3, 150};
inline constexpr Count kPnpGraspDetect{12, 150};
inline constexpr Count kPnpGraspPlan{27, 135};
inline constexpr Count kPnpGraspWrongObject{0, 135};
inline constexpr Count kPnpGraspExecute{13, 108};
inline constexpr Count kPnpPlaceLaser{1, 104};
inline constexpr Count kPnpPlacePlan{8, 103};
inline constexpr Count kPnpPlaceExecute{3, 95};
inline constexpr Count kPnpMovedNeighbour{13, 81};  // successful tasks with a neighbour moved
// Table 6 (8.3 timing), grasping and placing; the successful task's total, driving excluded.
inline constexpr StageSeconds kPnpGraspTiming{8.3, 6.0, 3.7, 4.9, 10.0, 17.1, 53.3};
inline constexpr StageSeconds kPnpPlaceTiming{9.5, 4.7, -1, -1, 1.1, 15.6, 35.1};
inline constexpr double kPnpTaskTotal_s = 129.9;

// Table 7 (8.4, automatic vs manual selection): failure counts per mode, of 50 attempts each.
inline constexpr Count kSelectionWrongObjectAuto{13, 50};
inline constexpr Count kSelectionWrongObjectManual{3, 50};
inline constexpr Count kSelectionExecuteAuto{4, 50};
inline constexpr Count kSelectionExecuteManual{7, 50};

}  // namespace scooter::experiment::paper
