#include "scooter/experiment/wall_ledger.hpp"

namespace scooter::experiment {
namespace {

struct ThreadWallLedger {
  bool running = false;
  WallPart current = WallPart::kNone;
  std::chrono::steady_clock::time_point since{};     // when `current` last began to be charged
  std::chrono::steady_clock::time_point interval{};  // when the interval began
  std::array<double, kWallParts> part_s{};           // by WallPart
};

thread_local ThreadWallLedger wall_ledger;

/// Charges the time since `since` to the current part.
void chargeWall(std::chrono::steady_clock::time_point now) {
  wall_ledger.part_s[static_cast<int>(wall_ledger.current)] +=
      std::chrono::duration<double>(now - wall_ledger.since).count();
  wall_ledger.since = now;
}

double wallPartSeconds(WallPart p) { return wall_ledger.part_s[static_cast<int>(p)]; }

}  // namespace

void WallLedger::begin() {
  wall_ledger = ThreadWallLedger{};
  wall_ledger.running = true;
  wall_ledger.since = wall_ledger.interval = std::chrono::steady_clock::now();
}

bool WallLedger::running() { return wall_ledger.running; }

TimingPart WallLedger::take() {
  const std::chrono::steady_clock::time_point now = std::chrono::steady_clock::now();
  chargeWall(now);
  TimingPart out;
  out.span_compute_s = std::chrono::duration<double>(now - wall_ledger.interval).count();
  out.capture_compute_s = wallPartSeconds(WallPart::kCapture);
  out.scene_compute_s = wallPartSeconds(WallPart::kScene);
  out.drive_compute_s = wallPartSeconds(WallPart::kDrive);
  out.settle_compute_s = wallPartSeconds(WallPart::kSettle);
  out.judge_compute_s = wallPartSeconds(WallPart::kJudge);
  out.user_compute_s = wallPartSeconds(WallPart::kUser);
  out.home_compute_s = wallPartSeconds(WallPart::kHome);
  out.io_compute_s = wallPartSeconds(WallPart::kIo);
  wall_ledger.part_s = {};
  wall_ledger.interval = now;
  return out;
}

WallPart WallLedger::enter(WallPart p) {
  const WallPart back = wall_ledger.current;
  if (!wall_ledger.running) return back;
  chargeWall(std::chrono::steady_clock::now());
  wall_ledger.current = p;
  return back;
}

void WallLedger::leave(WallPart back) {
  if (!wall_ledger.running) return;
  chargeWall(std::chrono::steady_clock::now());
  wall_ledger.current = back;
}

}  // namespace scooter::experiment
