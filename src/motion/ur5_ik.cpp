#include "scooter/motion/ur5_ik.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace scooter::motion {
namespace {

constexpr double kAlpha[6] = {M_PI / 2, 0, 0, M_PI / 2, -M_PI / 2, 0};

/// One DH link: Rz(theta) Tz(d) Tx(a) Rx(alpha).
Eigen::Isometry3d dhLink(double theta, double d, double a, double alpha) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.rotate(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()));
  T.translate(Eigen::Vector3d(a, 0, d));
  T.rotate(Eigen::AngleAxisd(alpha, Eigen::Vector3d::UnitX()));
  return T;
}

double wrap(double a) { return std::remainder(a, 2 * M_PI); }

}  // namespace

Eigen::Isometry3d Ur5Ik::dhForward(const wire::ArmVector& t) const {
  const double d[6] = {dh_.d1, 0, 0, dh_.d4, dh_.d5, dh_.d6};
  const double a[6] = {0, dh_.a2, dh_.a3, 0, 0, 0};
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 6; ++i) T = T * dhLink(t[i], d[i], a[i], kAlpha[i]);
  return T;
}

Ur5Ik::Ur5Ik(const Kinematics& k) {
  const auto& joints = Kinematics::armJointNames();
  for (int i = 0; i < 6; ++i) {
    lower_[i] = k.limits(joints[i]).lower;
    upper_[i] = k.limits(joints[i]).upper;
  }
  // The DH lengths from the links' origins at q = 0 (arm stretched along base_link's x): in
  // base_link, the elbow is |a2| out, wrist 1 |a2| + |a3| out, wrist 2 d4 to the side, wrist 3
  // d1 - d5 high and the flange d6 further to the side.
  const wire::ArmVector zero = wire::ArmVector::Zero();
  X_VB_ = k.linkPose("base_link", zero);
  auto at = [&](const char* link) -> Eigen::Vector3d {
    return (X_VB_.inverse() * k.linkPose(link, zero)).translation();
  };
  dh_.d1 = at("shoulder_link").z();
  dh_.a2 = -at("forearm_link").x();
  dh_.a3 = -(at("wrist_1_link").x() - at("forearm_link").x());
  dh_.d4 = at("wrist_2_link").y();
  dh_.d5 = dh_.d1 - at("tool0").z();
  dh_.d6 = at("tool0").y() - at("wrist_3_link").y();

  // base_link and the DH base differ by a turn about z (ur_description: pi); the flange frames by
  // a constant. Find both from q = 0 and check them on random configurations.
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  for (double yaw : {M_PI, 0.0}) {
    X_BD_ = Eigen::Isometry3d(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
    const Eigen::Isometry3d X_F_tool0 =
        (X_BD_ * dhForward(zero)).inverse() * (X_VB_.inverse() * k.linkPose("tool0", zero));
    double worst = 0;
    for (int n = 0; n < 20; ++n) {
      wire::ArmVector q;
      for (int i = 0; i < 6; ++i) q[i] = angle(rng);
      const Eigen::Isometry3d urdf = X_VB_.inverse() * k.linkPose("tool0", q);
      const Eigen::Isometry3d dh = X_BD_ * dhForward(q) * X_F_tool0;
      worst = std::max(worst, (urdf.matrix() - dh.matrix()).cwiseAbs().maxCoeff());
    }
    if (worst < 1e-9) {
      X_F_tcp_ = X_F_tool0 * (k.linkPose("tool0", zero).inverse() * k.linkPose("tcp", zero));
      return;
    }
  }
  throw std::runtime_error(
      "the URDF's arm (shoulder_pan .. wrist_3, base_link .. tool0) does not follow the UR5's DH "
      "structure; the closed-form IK cannot serve it");
}

Eigen::Isometry3d Ur5Ik::forward(const wire::ArmVector& q) const {
  return X_VB_ * X_BD_ * dhForward(q) * X_F_tcp_;
}

bool Ur5Ik::withinLimits(const wire::ArmVector& q) const {
  return (q.array() >= lower_.array() - 1e-12).all() && (q.array() <= upper_.array() + 1e-12).all();
}

std::vector<wire::ArmVector> Ur5Ik::solve(const Eigen::Isometry3d& X_VTcp) const {
  // The flange in the DH base.
  const Eigen::Isometry3d T = (X_VB_ * X_BD_).inverse() * X_VTcp * X_F_tcp_.inverse();
  const Eigen::Matrix3d& R = T.linear();
  const Eigen::Vector3d p = T.translation();
  const double d1 = dh_.d1, a2 = dh_.a2, a3 = dh_.a3, d4 = dh_.d4, d5 = dh_.d5, d6 = dh_.d6;
  std::vector<wire::ArmVector> out;

  // q1: the wrist centre (frame 5's origin) seen from above lies d4 off the shoulder's plane.
  const Eigen::Vector3d p5 = p - d6 * R.col(2);
  const double r = std::hypot(p5.x(), p5.y());
  if (r < std::abs(d4) - 1e-12) return out;  // inside the shoulder's cylinder: unreachable
  const double phi = std::atan2(p5.y(), p5.x());
  const double psi = std::acos(std::clamp(d4 / r, -1.0, 1.0));
  for (double s1 : {1.0, -1.0}) {
    const double q1 = phi + s1 * psi + M_PI / 2;
    const double c1 = std::cos(q1), sn1 = std::sin(q1);
    // q5: the flange's offset along frame 1's z.
    const double c5 = (p.x() * sn1 - p.y() * c1 - d4) / d6;
    if (std::abs(c5) > 1 + 1e-9) continue;
    for (double s5 : {1.0, -1.0}) {
      const double q5 = s5 * std::acos(std::clamp(c5, -1.0, 1.0));
      const double sin5 = std::sin(q5);
      // q6: frame 1's z (s1, -c1, 0) seen in the flange's axes is (s5 c6, -s5 s6, c5).
      double q6 = 0;
      if (std::abs(sin5) > 1e-9) {
        const Eigen::Vector3d x = R.col(0), y = R.col(1);
        q6 = std::atan2(-(y.x() * sn1 - y.y() * c1) / sin5, (x.x() * sn1 - x.y() * c1) / sin5);
      }
      // The planar chain q2, q3, q4 from frame 1 to frame 4.
      const Eigen::Isometry3d T01 = dhLink(q1, d1, 0, kAlpha[0]);
      const Eigen::Isometry3d T46 = dhLink(q5, d5, 0, kAlpha[4]) * dhLink(q6, d6, 0, kAlpha[5]);
      const Eigen::Isometry3d T14 = T01.inverse() * T * T46.inverse();
      const double px = T14.translation().x(), py = T14.translation().y();
      const double c3 = (px * px + py * py - a2 * a2 - a3 * a3) / (2 * a2 * a3);
      if (std::abs(c3) > 1 + 1e-9) continue;
      for (double s3 : {1.0, -1.0}) {
        const double q3 = s3 * std::acos(std::clamp(c3, -1.0, 1.0));
        const double q2 =
            std::atan2(py, px) - std::atan2(a3 * std::sin(q3), a2 + a3 * std::cos(q3));
        // R14 = Rz(q2 + q3 + q4) Rx(pi/2).
        const Eigen::Matrix3d M =
            T14.linear() *
            Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
        const double q234 = std::atan2(M(1, 0), M(0, 0));
        wire::ArmVector q;
        q << q1, q2, q3, q234 - q2 - q3, q5, q6;
        for (int i = 0; i < 6; ++i) q[i] = wrap(q[i]);
        if (withinLimits(q)) out.push_back(q);
      }
    }
  }
  return out;
}

wire::ArmVector Ur5Ik::nearestEquivalent(const wire::ArmVector& q,
                                         const wire::ArmVector& reference) const {
  wire::ArmVector out = q;
  for (int i = 0; i < 6; ++i) {
    double v = reference[i] + std::remainder(q[i] - reference[i], 2 * M_PI);
    if (v > upper_[i]) v -= 2 * M_PI;
    if (v < lower_[i]) v += 2 * M_PI;
    out[i] = (v >= lower_[i] && v <= upper_[i]) ? v : q[i];
  }
  return out;
}

std::vector<wire::ArmVector> Ur5Ik::solveNear(const Eigen::Isometry3d& X_VTcp,
                                              const wire::ArmVector& reference) const {
  std::vector<wire::ArmVector> out = solve(X_VTcp);
  for (auto& q : out) q = nearestEquivalent(q, reference);
  std::stable_sort(out.begin(), out.end(), [&](const auto& a, const auto& b) {
    return (a - reference).norm() < (b - reference).norm();
  });
  return out;
}

}  // namespace scooter::motion
