#pragma once
// Where a protocol trial's wall time goes outside the stack's stage clocks (TimingPart in
// attempt_line.hpp): each trial's thread keeps a ledger that charges every moment to exactly one
// part, the innermost ScopedWallPart alive (or none). The sink takes the ledger once per line.
// Clocks only: nothing here changes what a trial does.

#include <array>
#include <chrono>

#include "scooter/experiment/attempt_line.hpp"

namespace scooter::experiment {

/// The parts of TimingPart a ScopedWallPart can charge (span is the interval itself); kNone is
/// time no part names ("other"), kIo the last.
enum class WallPart { kNone, kCapture, kScene, kDrive, kSettle, kJudge, kUser, kHome, kIo };
constexpr int kWallParts = static_cast<int>(WallPart::kIo) + 1;

/// The calling thread's ledger.
class WallLedger {
 public:
  /// Starts the thread's ledger at a trial's start: every part zero, the interval from now.
  static void begin();
  /// Whether begin() was called on this thread (protocol runs; other commands keep no ledger).
  static bool running();
  /// The interval since begin() or the last take(): its span and parts; the next starts now.
  /// Precondition: running().
  static TimingPart take();

 private:
  friend class ScopedWallPart;
  static WallPart enter(WallPart part);  // returns the part it interrupts
  static void leave(WallPart back);
};

/// Charges its lifetime to `part` on the calling thread (an inner one of another part charges
/// its own lifetime to its own part and hands back). Without a running ledger it does nothing.
class ScopedWallPart {
 public:
  explicit ScopedWallPart(WallPart part) : back_(WallLedger::enter(part)) {}
  ~ScopedWallPart() { WallLedger::leave(back_); }
  ScopedWallPart(const ScopedWallPart&) = delete;
  ScopedWallPart& operator=(const ScopedWallPart&) = delete;

 private:
  WallPart back_;
};

}  // namespace scooter::experiment
