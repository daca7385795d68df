#include "gazed/sim/arm_joints.hpp"

#include <Eigen/Dense>

#include <cmath>

namespace gazed::sim {

namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

// A rotation error counts as much as 1000 mm per radian (1 mrad = 1 mm at the arm's reach).
constexpr double kRotationScaleMm = 1000.0;

/// The pose error of TOOL at joints q from `goal`: position (mm) and rotation vector (scaled).
Vec6 error_of(const kin::PumaModel& puma, const kin::Loc& tool, const std::array<double, 6>& q,
              const ArmPose& goal) {
  const kin::Transform t = puma.lab_from_t6(q) * kin::relative_transform(tool);
  Vec6 e;
  e.head<3>() = goal.position_lab - t.translation();
  const Eigen::AngleAxisd r(goal.lab_from_tool * t.linear().transpose());
  e.tail<3>() = r.axis() * r.angle() * kRotationScaleMm;
  return e;
}

}  // namespace

ArmJoints::ArmJoints(const ArmSetup& arm, const ArmPose& reference) : arm_(arm) {
  // From the L-shaped zero to the reference pose in steps (a continuation): the damped solve
  // of each step starts close to its answer.
  const kin::Transform zero =
      arm_.puma.lab_from_t6({0, 0, 0, 0, 0, 0}) * kin::relative_transform(arm_.tool);
  const Eigen::Quaterniond q0(zero.linear()), q1(reference.lab_from_tool);
  std::optional<std::array<double, 6>> q = std::array<double, 6>{0, 0, 0, 0, 0, 0};
  // Off the wrist's singularity (joint 5 at 0) before the first step.
  (*q)[4] = 0.3;
  constexpr int kSteps = 20;
  for (int k = 1; k <= kSteps && q; ++k) {
    const double s = static_cast<double>(k) / kSteps;
    ArmPose p;
    p.position_lab = (1 - s) * zero.translation() + s * reference.position_lab;
    p.lab_from_tool = q0.slerp(s, q1).toRotationMatrix();
    q = solve(p, *q);
  }
  reference_ = q;
}

std::optional<std::array<double, 6>> ArmJoints::joints_rad(const ArmPose& pose) const {
  if (!reference_) return std::nullopt;
  return solve(pose, *reference_);
}

std::optional<std::array<double, 6>> ArmJoints::solve(const ArmPose& pose,
                                                      const std::array<double, 6>& start) const {
  std::array<double, 6> q = start;
  constexpr double kStep = 1e-7;     // rad, numerical Jacobian
  constexpr double kDamping = 1e-6;  // Levenberg-Marquardt
  for (int it = 0; it < 50; ++it) {
    const Vec6 e = error_of(arm_.puma, arm_.tool, q, pose);
    if (e.norm() < 1e-9) return q;
    Mat6 j;
    for (int c = 0; c < 6; ++c) {
      std::array<double, 6> qp = q;
      qp[static_cast<std::size_t>(c)] += kStep;
      j.col(c) = (e - error_of(arm_.puma, arm_.tool, qp, pose)) / kStep;
    }
    const Vec6 dq =
        (j.transpose() * j + kDamping * Mat6::Identity()).ldlt().solve(j.transpose() * e);
    // At most 0.2 rad a step: the solve stays on the branch it started on.
    const double scale = std::min(1.0, 0.2 / std::max(dq.cwiseAbs().maxCoeff(), 1e-300));
    for (std::size_t i = 0; i < 6; ++i) q[i] += scale * dq[static_cast<Eigen::Index>(i)];
  }
  return error_of(arm_.puma, arm_.tool, q, pose).norm() < 1e-6 ? std::optional(q) : std::nullopt;
}

namespace {

class JointCircle final : public Scenario {
 public:
  JointCircle(const ArmSetup& arm, const std::array<double, 6>& centre)
      : arm_(arm), centre_(centre) {}
  std::string_view name() const override { return "joint-circle"; }
  std::optional<std::array<double, 6>> joints_rad(double t_s) const override {
    const double w = 2.0 * kin::kPi / kCirclePeriodS;
    const double t = warped_time(t_s, kStartRampS);
    std::array<double, 6> q = centre_;
    q[0] += kin::deg_to_rad(kJointCircleJ1Deg) * std::cos(w * t);
    q[1] += kin::deg_to_rad(kJointCircleJ2Deg) * std::sin(w * t);
    return q;
  }
  ArmPose arm(double t_s) const override {
    const kin::Transform t =
        arm_.puma.lab_from_t6(*joints_rad(t_s)) * kin::relative_transform(arm_.tool);
    return ArmPose{t.translation(), t.linear()};
  }
  TargetState target(double) const override { return {kCircleTarget, kin::Vec3::Zero()}; }

 private:
  ArmSetup arm_;
  std::array<double, 6> centre_;
};

}  // namespace

std::unique_ptr<Scenario> make_joint_circle(const ArmSetup& arm) {
  const kin::Transform c = kin::lab_from_tool(kCircleCentre);
  const ArmPose centre{c.translation(), c.linear()};
  const auto q = ArmJoints(arm, centre).joints_rad(centre);
  if (!q) return nullptr;
  return std::make_unique<JointCircle>(arm, *q);
}

}  // namespace gazed::sim
