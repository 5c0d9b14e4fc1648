#pragma once
// Grasp pose detection in the spirit of GPD (ten Pas et al.; paper §6.2, DESIGN §3): 6-DOF
// candidates for the Robotiq 2F-85 from local surface frames at points sampled on the segment,
// kept when the closing region holds object points and the hand misses the full cloud, scored by
// a small classifier interface (geometric antipodal scorer first).

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "scooter/grasping/grasp.hpp"
#include "scooter/grasping/hand_geometry.hpp"
#include "scooter/perception/point_cloud.hpp"
#include "scooter/perception/segmenter.hpp"
#include "scooter/wire/types.hpp"

namespace scooter::grasping {

struct DetectorParams {
  HandGeometry hand;
  int seeds = 120;                   // points sampled from the segment
  int max_object_points = 4000;      // the segment thinned evenly to this many for the search
                                     //   (normals still use every point)
  std::uint64_t seed = 0;            // sampling seed
  double normal_radius_m = 0.01;     // normals and local frames (GPD: 1 cm)
  int orientations = 8;              // hand rotations about the curvature axis over [-90, 90) deg
  int lateral_steps = 10;            // finger placements along the closing direction
  int min_closing_points = 10;       // (thinned) object points between the fingers
  double width_margin_m = 0.004;     // added to the measured width (both sides)
  double collision_voxel_m = 0.003;  // the full cloud thinned for collision checks
  // Occlusion reasoning (when the full cloud carries its sensors' calibration and pixels): a
  // finger, open and on its way in along the approach, must stay where some sensor saw free
  // space; space hidden behind a seen surface may be the unseen part of the object (the far face
  // of a box no front sensor sees).
  bool occlusion_check = true;
  // Told the support (detectOn), the unseen space is estimated (grasping/unseen_estimate.hpp:
  // below seen surfaces, the target's far side mirrored): a finger may enter unseen space the
  // estimate leaves empty, and the target's estimated far side counts in the width. Off: every
  // sample of the fingers must be seen free.
  bool unseen_estimate = true;
  double occlusion_margin_m = 0.006;  // a point this far behind the first surface still counts
                                      //   as seen (depth noise)
  double approach_sweep_m = 0.06;     // the fingers' way in, behind their final position, checked
  double friction = 0.5;              // Coulomb coefficient of the antipodal test
  double hidden_contact = 0.15;       // a jaw without a seen good contact counts as unseen (half
                                      //   credit) when this much of the slab inside it is hidden
  double unseen_max_tilt_deg = 45;    // ... and the closing direction is within this of the
                                      //   support plane (AntipodalScorer)
  // Told the surface the object stands on (detectOn): no part of the hand, nor the fingers' way
  // in, nearer it than this. 5 mm: the robot's collision model (the URDF's finger boxes, 21.5 mm
  // ahead of the tcp) reaches 3.5 mm past this hand's fingertips (pad_center_m, 18 mm), and the
  // planner must not find it in the surface; 1.5 mm to spare.
  double support_clearance_m = 0.005;
  double min_score = 0.3;  // keep grasps scoring at least this (scores in [0, 1]);
                           //   params/stack.yaml sets it from the grasp evaluator's
                           //   calibration (`grasp-eval`, calibration.json)
  // The score calibrated against the grasp evaluator (its calibration.json steps): each entry
  // {score, success}, scores increasing: from that score up to the next, a grasp is held with
  // that chance (success non-decreasing, in [0, 1]). Grasp::success reads it; empty: -1.
  std::vector<std::pair<double, double>> score_calibration;
  double dedupe_distance_m = 0.01;  // a grasp this close to a better one ...
  double dedupe_angle_deg = 20;     // ... and turned less than this is a duplicate
  int max_grasps = 100;
  enum class Normals { kTowardViewpoint, kOutwardFromCentroid } normals = Normals::kTowardViewpoint;
};

/// The chance of holding a grasp scoring `score`, from a calibration (DetectorParams::
/// score_calibration; below its first score, its first step's); -1 for an empty one.
double calibratedSuccess(const std::vector<std::pair<double, double>>& calibration, double score);

/// Reads the `grasping:` section of a stack parameter file (params/stack.yaml); keys left out
/// keep their defaults; unknown keys, wrong types and broken rules are errors with file and line.
DetectorParams loadDetectorParams(const std::filesystem::path& yaml_path);

/// One candidate before scoring: the hand pose and what lies between the fingers.
struct Candidate {
  Eigen::Isometry3d X_VG = Eigen::Isometry3d::Identity();  // tcp: between the pads
  double width_m = 0;
  std::vector<Eigen::Vector3f> closing_points_G;  // in the hand frame
  std::vector<Eigen::Vector3f> closing_normals_G;
  // For each jaw (0: at -y, 1: at +y), the fraction of the slab just inside its contact (8 mm
  // from the outermost point between the fingers) that no sensor saw (-1: no calibration to
  // tell). High: the jaw's surface lies hidden (a box's far face below its seen top); low: the
  // jaw meets only the points seen, as they are (an edge, say).
  float jaw_hidden[2] = {-1, -1};
  // The closing direction (the hand frame's y) along "up": the support's normal when the
  // detector was told the surface the object stands on, else the vehicle's z.
  float closing_up = 0;
};

/// The classifier: a score in [0, 1] for a candidate. Small on purpose, so a learned scorer can
/// replace the geometric one.
class GraspScorer {
 public:
  virtual ~GraspScorer() = default;
  virtual double score(const Candidate& candidate, const HandGeometry& hand) const = 0;
};

/// Antipodal quality (GPD labels its training data this way): f_l, f_r = the fraction of contact
/// points on each jaw whose surface normal lies in the friction cone of that jaw's closing
/// direction. Both jaws' contacts good: sqrt(f_l f_r). One jaw without a good contact: if that
/// jaw closes through space no sensor saw (the far face of a box, which no front sensor sees) its
/// surface is unseen, not bad: 0.5 f of the other jaw; if it closes through seen free space it
/// meets only what was seen (an edge): 0. "Hidden": at least `hidden_contact` of the slab inside
/// the jaw's contact (Candidate::jaw_hidden). Without calibration to tell, the unseen reading.
/// The unseen reading also needs a closing direction within `unseen_max_tilt_deg` of the support
/// plane: the credit stands on the object's unseen side mirroring its seen one, as the far side
/// of a thing standing on a surface does (its faces stand on the surface; the sensors, in front
/// and above, miss the far ones). A jaw closing along the surface's normal has the underside of
/// what it grasps to close on (the sensors look down), and on a standing object an underside
/// above the surface is an overhang (a lid's rim, a handle's edge): nothing says it is there to
/// hold. Times a fill term for how much of the finger height the closing region covers (0.5 ..
/// 1). In [0, 1]: above 0.5 only with both jaws' contacts seen and good.
class AntipodalScorer : public GraspScorer {
 public:
  explicit AntipodalScorer(double friction, double hidden_contact = 0.15,
                           double unseen_max_tilt_deg = 45)
      : friction_(friction),
        hidden_contact_(hidden_contact),
        unseen_max_up_(std::sin(unseen_max_tilt_deg * M_PI / 180)) {}
  double score(const Candidate& candidate, const HandGeometry& hand) const override;

 private:
  double friction_;
  double hidden_contact_;
  double unseen_max_up_;  // |closing . up| at most this for the unseen reading
};

/// What every detector is: two clouds in (the segment seeds candidates, the full cloud only
/// vetoes hands that collide), grasps out, best first, scores in [0, 1].
class GraspDetector {
 public:
  virtual ~GraspDetector() = default;
  virtual std::vector<Grasp> detect(const perception::PointCloud& full,
                                    const perception::PointCloud& segment) const = 0;
  /// The same, told the surface the object stands on (the segmenter's removed plane under it):
  /// a detector that models it keeps the hand above it, its fingertips free to reach down past
  /// the object's lowest seen points, instead of meeting the surface's points as obstacles. The
  /// default ignores it.
  virtual std::vector<Grasp> detectOn(const perception::PointCloud& full,
                                      const perception::PointCloud& segment,
                                      const perception::Plane& support) const {
    (void)support;
    return detect(full, segment);
  }
};

/// Ours: GPD's candidate search with a pluggable scorer.
class OurGraspDetector : public GraspDetector {
 public:
  explicit OurGraspDetector(DetectorParams params = {},
                            std::shared_ptr<const GraspScorer> scorer = nullptr);
  std::vector<Grasp> detect(const perception::PointCloud& full,
                            const perception::PointCloud& segment) const override;
  /// The surface's points (within its surface_m) are no obstacles; the plane is: every hand
  /// stays support_clearance_m above it.
  std::vector<Grasp> detectOn(const perception::PointCloud& full,
                              const perception::PointCloud& segment,
                              const perception::Plane& support) const override;
  /// The unscored candidates (step 1), for tests and pictures; `support` as detectOn's.
  std::vector<Candidate> candidates(const perception::PointCloud& full,
                                    const perception::PointCloud& segment,
                                    const perception::Plane* support = nullptr) const;
  const DetectorParams& params() const { return params_; }

 private:
  std::vector<Grasp> scored(std::vector<Candidate> candidates) const;
  DetectorParams params_;
  std::shared_ptr<const GraspScorer> scorer_;
};

/// A detector that is another program, so a user can plug in GPD itself or a learned detector:
/// the command template's {full}, {segment} and {out} are replaced by paths of two PCD files it
/// reads (vehicle frame, binary, field `label` = sensor) and the JSON file it must write (schema
/// in grasp_io.hpp). Throws GraspDetectorError when the program fails, times out or writes
/// garbage: the workflow records that attempt as a grasp detection failure.
class ExternalGraspDetector : public GraspDetector {
 public:
  explicit ExternalGraspDetector(std::string command_template, double timeout_s = 120);
  std::vector<Grasp> detect(const perception::PointCloud& full,
                            const perception::PointCloud& segment) const override;

 private:
  std::string command_;
  double timeout_s_;
};

struct GraspDetectorError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace scooter::grasping
