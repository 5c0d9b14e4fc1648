#pragma once
// The simulated expert user (DESIGN §1, paper §5.1): the one person of every protocol. A person
// sees the object, so the user aims with ground truth: the laser from the hand at a visible point
// of the target, with a seeded angular jitter of the hand, as a person holding a pointer would.
// The hand holds the device on the line from the eyes to the point (SeatedUser::handFor_W); when
// that line meets something first (the arm, the basket) the person leans and moves the hand to
// the first posture from which it is clear, and a point seen from none is not aimed at.
// At the keys, the first press comes after aiming one beam at the target (again, from the next
// posture, each time the monitor says the sensors saw no spot), the second after lighting the
// second beam to confirm. In manual selection the user then looks at the monitor and
// at the scene: toggles to the first cluster (in the monitor's order) whose gripper outline is on
// the target, by the shorter way round, and confirms; with none on it, cancels.

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "scooter/twin/world.hpp"
#include "scooter/wire/types.hpp"

namespace scooter::twin {

struct ExpertUserParams {
  double hand_jitter_deg = 0.4;  // standard deviation of the aiming direction
  int max_tries = 40;            // re-aims until the lit beam lands on the target
};

struct Aim {
  bool on_target = false;
  Eigen::Vector3d aimed_W = Eigen::Vector3d::Zero();  // the point the user meant
  Eigen::Vector3d hit_W = Eigen::Vector3d::Zero();    // where the first beam landed
  std::string hit_geom;                               // on what (nothing: into the void)
  Eigen::Vector3d hand_W = Eigen::Vector3d::Zero();   // where the device was held, last
  int tries = 0;
};

/// Whether the user, from where the scooter stands, can point the beam at `p_W`: its first hit
/// is on `object`'s body when one is named (the centre or one of a few points around it a person
/// would aim at), else within 2 cm of p_W, from any of the hand's postures (SeatedUser::handFor_W).
/// No jitter; the device is not moved.
bool canPoint(World& world, const Eigen::Vector3d& p_W, const std::string& object = "");
/// The first of the hand's postures (SeatedUser::handFor_W) from `from` on, in the order a person
/// tries them, whose line to p_W reaches it (its first hit on `body` when >= 0, else within 2 cm
/// of p_W): what a person leaning to see past the arm finds. Nothing if none does.
std::optional<int> clearPosture(const World& world, const Eigen::Vector3d& p_W, int body = -1,
                                int from = 0);

class ExpertUser {
 public:
  ExpertUser(World& world, std::uint64_t seed, ExpertUserParams params = {});

  // ---- The hand with the laser device --------------------------------------------------------
  /// Aims the first beam at a visible point of `object` and lights `beams` (1 aiming, 2
  /// confirming; the second beam lands where the device's geometry puts it). If the beam cannot
  /// be made to land on the object in max_tries, the last aim stays and on_target is false.
  Aim aimAt(const std::string& object, int beams);
  /// Aims the first beam at a spot on a surface (a place tag); on target when it lands within
  /// radius_m of it.
  Aim aimAtSpot(const Eigen::Vector3d& spot_W, double radius_m, int beams);

  // ---- At the keys ---------------------------------------------------------------------------
  /// The next object to point at (the next press is its first). `part_V`: which part of it the
  /// person aims at, as fractions of the object's half extents along the vehicle's axes (x right,
  /// y forward, z up, as the user sees it); zero: near its middle. After a failed pick a person
  /// aims at another part (kAimParts).
  void pointAt(const std::string& target, const Eigen::Vector3d& part_V = Eigen::Vector3d::Zero());
  /// The parts of an object a person aims at after a failure, in the order tried: its middle, its
  /// top, its left, its right, its lower half (fractions of the half extents in the vehicle's
  /// axes), each with its name for the record.
  struct AimPart {
    const char* name;
    Eigen::Vector3d part_V;
  };
  static const std::vector<AimPart>& aimParts();
  /// The next spot to point at on a surface (a place tag; the beam within 2 cm of it).
  void pointAtSpot(const Eigen::Vector3d& spot_W);
  /// The key press the workflow waits for, given what the monitor shows; nothing if the beam
  /// cannot be made to land on the target.
  std::optional<wire::KeyEvent> press(const wire::MonitorFrame& monitor = {});
  /// Where the user will put the object being pointed at (8.3): the place surface (nothing:
  /// nowhere yet, as in 8.1, 8.2 and 8.4), how far above it the user has seen the arm bring a
  /// held thing before it lowers it (the planner's place_approach_m), and how high the user has
  /// seen a hand from above go where the user parks for a place (its tcp, m above the floor:
  /// motion::topDownReach_m at twin::kComfortableReach_m). Until the next pointAt.
  void willPlaceOn(const Surface& surface, double lowered_from_m, double top_down_reach_m);
  /// What the expert knows of the place when choosing the grasp: the surface's top (m in the
  /// world), the free height over it (World::clearanceAbove_m), how far above it a held thing
  /// is brought before it is lowered, and the top-down hand's highest tcp there.
  struct PlaceIntent {
    double z_W = 0;
    double clearance_m = std::numeric_limits<double>::infinity();
    double lowered_from_m = 0.10;
    double top_down_reach_m = std::numeric_limits<double>::infinity();
  };
  /// The cluster a person would choose for `target` on this monitor frame: the first (the
  /// stack's best) whose grip point lies on the target; -1 if none shown is on it (before
  /// 8b657d1 the nearest one was confirmed then). With a place (8.3) that a top-down hand cannot
  /// put the object down on, a hand that is not top-down, if one is shown on the target: a person
  /// who has watched the arm put things down knows a hand from above brings its wrist over the
  /// object, so that
  /// - under a board (a shelf's next one) a hand from above needs the object's height, the
  ///   hand's length from the grip point to the wrist (World::tcpToWrist_m, 0.225 m) and the
  ///   height it is lowered from (PlaceIntent::lowered_from_m, 10 cm), and the shelves' 0.29 m is
  ///   too little for any object: the hand nearest level (from the front, as a person puts a
  ///   thing on a shelf), if one is more than 22.5° from top-down;
  /// - up high, a hand from above holds the object at its grip point's height over its bottom:
  ///   where that tcp would stand above the top-down hand's reach (PlaceIntent::top_down_reach_m,
  ///   1.10 m 0.5 m ahead on the derived mount, models/README.md), the first on the target that
  ///   is not top-down (more than 22.5° from straight down) or whose grip is low enough. A hand
  ///   tilted 45° reaches 1.30 m there (docs/protocols.md, protocol 8.3).
  static int chooseCluster(const World& world, const std::string& target,
                           const wire::MonitorFrame& monitor,
                           std::optional<PlaceIntent> place = std::nullopt);
  /// The order an expert takes objects in: nearest the arm's base first (nothing stands
  /// between the arm and it).
  static std::vector<std::string> order(const World& world, std::vector<std::string> objects);
  /// The last aim at the keys (the twin's ground truth, for the attempt's record).
  const Aim& lastAim() const { return last_aim_; }
  /// Whether, since the last pointAt, the expert cancelled a manual selection because no cluster
  /// shown was on the target (the expert never confirms a grasp off the target: the judge counts
  /// it as a grasp-detection failure, as the paper's 8.3 does, and the user re-triggers).
  bool cancelledOffTarget() const { return cancelled_off_target_; }

 private:
  /// Points the device from the hand at a point, with the hand's jitter; what the lit beam hits.
  /// Takes the first posture, from the present one on, whose line to aimed_W reaches it (`body`,
  /// or within 2 cm when -1); false, with what the line from the seat meets in `aim`, if none.
  bool takePosture(const Eigen::Vector3d& aimed_W, int body, Aim* aim);
  std::vector<LaserHit> point(const Eigen::Vector3d& aimed_W, int posture,
                              std::normal_distribution<double>& jitter, Eigen::Vector3d* origin,
                              Eigen::Vector3d* direction);

  World& world_;
  ExpertUserParams params_;
  std::mt19937_64 rng_;
  std::string target_;
  Eigen::Vector3d part_V_ = Eigen::Vector3d::Zero();  // pointAt's part of the target
  std::optional<Eigen::Vector3d> spot_;
  std::optional<PlaceIntent> place_;  // willPlaceOn
  int presses_ = 0;
  int posture_ = 0;  // the hand's posture (SeatedUser::handFor_W), kept from aim to aim
  Aim last_aim_;
  bool cancelled_off_target_ = false;
};

}  // namespace scooter::twin
