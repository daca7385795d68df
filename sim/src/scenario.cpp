#include "gazed/sim/scenario.hpp"

#include "gazed/sim/arm_joints.hpp"

#include "gazed/control/so3.hpp"
#include "gazed/sim/rng.hpp"
#include "gazed/sim/tracker.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace gazed::sim {

std::vector<TargetEvent> Scenario::target_events(double) const {
  return {TargetEvent{0.0, target(0.0)}};
}

ValueRate smooth_triangle(double t, double lo, double hi, double v, double b) {
  // Constant speed v between the ends; a reversal is a parabola of duration b centred on the
  // corner of the unblended triangle, which is placed b v / 4 beyond the end so that the
  // parabola's apex is the end exactly.
  const double excess = v * b / 4.0;
  const double leg = (hi - lo + 2.0 * excess) / v;  // corner to corner
  const double period = 2.0 * leg;
  double u = std::fmod(t, period);
  if (u < 0) u += period;
  const double lo_c = lo - excess, hi_c = hi + excess;
  auto near = [&](double corner) { return std::fabs(u - corner) < 0.5 * b; };
  if (near(0.0) || near(period)) {
    const double s = near(0.0) ? u : u - period;
    return {lo_c + v * (s * s + b * b / 4.0) / b, 2.0 * v * s / b};
  }
  if (near(leg)) {
    const double s = u - leg;
    return {hi_c - v * (s * s + b * b / 4.0) / b, -2.0 * v * s / b};
  }
  if (u < leg) return {lo_c + v * u, v};
  return {hi_c - v * (u - leg), -v};
}

double minimum_jerk(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * s * (10.0 + s * (-15.0 + 6.0 * s));
}

double warped_time(double t, double ramp) {
  if (t <= 0) return 0.0;  // at rest before the start
  if (ramp <= 0 || t >= ramp) return t - 0.5 * std::max(0.0, ramp);
  const double x = t / ramp;  // integral of minimum_jerk from 0 to x, times ramp
  return ramp * x * x * x * x * (2.5 + x * (-3.0 + x));
}

namespace {

ArmPose pose_of(const kin::Loc& loc) {
  return ArmPose{kin::Vec3(loc.x, loc.y, loc.z), kin::lab_from_tool_rotation(loc.o, loc.a, loc.t)};
}

/// TR394 7: radius 150 mm in the LAB y-z plane, 10.9 s a revolution, centred on the initial
/// location (ERRATA: "take the initial location as the centre"), starting at rest at +y and
/// coming up to the circle's speed (86.5 mm/s) in kStartRampS, anticlockwise seen from +x.
ArmPose circle_pose(double t_s) {
  static const kin::Mat3 orientation =
      kin::lab_from_tool_rotation(kCircleCentre.o, kCircleCentre.a, kCircleCentre.t);  // fixed
  const double w = 2.0 * kin::kPi / kCirclePeriodS;
  const double t = warped_time(t_s, kStartRampS);
  const kin::Vec3 centre(kCircleCentre.x, kCircleCentre.y, kCircleCentre.z);
  return ArmPose{centre + kCircleRadiusMm * kin::Vec3(0.0, std::cos(w * t), std::sin(w * t)),
                 orientation};
}

class Circle final : public Scenario {
 public:
  std::string_view name() const override { return "circle"; }
  ArmPose arm(double t) const override { return circle_pose(t); }
  TargetState target(double) const override { return {kCircleTarget, kin::Vec3::Zero()}; }
};

/// The circle with a wrist swing: the head turns (pans and tilt must follow a rotation of the
/// TOOL), where the circle only translates it. Peak swing rate 2 pi A / T = 4.2 deg/s.
class CircleSwing final : public Scenario {
 public:
  std::string_view name() const override { return "circle-swing"; }
  ArmPose arm(double t_s) const override {
    ArmPose p = circle_pose(t_s);
    const double swing = kin::deg_to_rad(kSwingAmplitudeDeg) *
                         std::sin(2.0 * kin::kPi * warped_time(t_s, kStartRampS) / kSwingPeriodS);
    p.lab_from_tool = control::so3_exp(kin::Vec3(0.0, 0.0, swing)) * p.lab_from_tool;
    return p;
  }
  TargetState target(double) const override { return {kCircleTarget, kin::Vec3::Zero()}; }
};

/// TR394 8: Y from 0 to 1000 mm at 1000 mm/s and back, reversals blended over 0.2 s.
class SweepY final : public Scenario {
 public:
  std::string_view name() const override { return "sweep-y"; }
  ArmPose arm(double t) const override {
    kin::Loc loc = kSweepStart;
    loc.y = smooth_triangle(t, 0.0, 1000.0, 1000.0, 0.2).value;
    return pose_of(loc);
  }
  TargetState target(double) const override { return {kSweepTarget, kin::Vec3::Zero()}; }
};

/// TR394 8 (ERRATA 10): O from -6.40° to -0.67° at 5.73 °/s (0.1 rad/s) and back.
class SweepO final : public Scenario {
 public:
  std::string_view name() const override { return "sweep-o"; }
  ArmPose arm(double t) const override {
    kin::Loc loc = kSweepStart;
    loc.o = kin::deg_to_rad(smooth_triangle(t, -6.40, -0.67, 5.73, 0.2).value);
    return pose_of(loc);
  }
  TargetState target(double) const override { return {kSweepTarget, kin::Vec3::Zero()}; }
};

/// Fast point-to-point moves (minimum jerk, 0.3 s) between four locations around the TR394 7
/// pose, one every 2.5 s: +100 mm in y, +80 mm in z, then O +5° with y back, then home.
class Step final : public Scenario {
 public:
  std::string_view name() const override { return "step"; }
  ArmPose arm(double t) const override {
    static constexpr double kHold = 2.5, kMove = 0.3;
    static constexpr std::array<std::array<double, 4>, 4> kWaypoints{
        {{0, 0, 0, 0}, {100, 0, 0, 0}, {100, 80, 0, 0}, {0, 80, 5, 0}}};  // dy, dz, dO (deg)
    const double u = std::max(0.0, t);
    const auto k = static_cast<std::size_t>(std::floor(u / kHold));
    const double s = minimum_jerk((u - static_cast<double>(k) * kHold) / kMove);
    // The move at the start of slot k ends at waypoint k; the run starts at rest at home.
    const auto& from = k == 0 ? kWaypoints[0] : kWaypoints[(k + 3) % 4];
    const auto& to = kWaypoints[k % 4];
    kin::Loc loc = kCircleCentre;
    loc.y += from[0] + s * (to[0] - from[0]);
    loc.z += from[1] + s * (to[1] - from[1]);
    loc.o += kin::deg_to_rad(from[2] + s * (to[2] - from[2]));
    return pose_of(loc);
  }
  TargetState target(double) const override { return {kCircleTarget, kin::Vec3::Zero()}; }
};

/// Smooth random 6-DOF motion about the TR394 7 pose: per LAB axis, three sinusoids of random
/// frequency (0.05-0.4 Hz) and phase, for the position and for a rotation vector applied in
/// LAB. Speeds are bounded by construction: |v| <= 120 mm/s, |w| <= about 8 °/s.
class Random final : public Scenario {
 public:
  explicit Random(std::uint64_t seed) {
    Rng rng = Rng::derived(seed, 17);
    const double v_axis = 120.0 / std::sqrt(3.0);                 // mm/s per axis
    const double w_axis = kin::deg_to_rad(8.0) / std::sqrt(3.0);  // rad/s per axis
    for (std::size_t dof = 0; dof < 6; ++dof) {
      for (auto& c : components_[dof]) {
        c.omega = 2.0 * kin::kPi * rng.uniform(0.05, 0.4);
        c.phase = rng.uniform(0.0, 2.0 * kin::kPi);
        const double rate_share = (dof < 3 ? v_axis : w_axis) / 3.0 * rng.uniform(0.3, 1.0);
        c.amplitude = rate_share / c.omega;  // so that |amplitude * omega| <= the axis's share
      }
    }
    base_ = pose_of(kCircleCentre);
  }
  std::string_view name() const override { return "random"; }
  ArmPose arm(double t_s) const override {
    const double t = warped_time(t_s, kStartRampS);  // starts at rest
    std::array<double, 6> d{};
    for (std::size_t dof = 0; dof < 6; ++dof)
      for (const auto& c : components_[dof])
        d[dof] += c.amplitude * std::sin(c.omega * t + c.phase);
    ArmPose p = base_;
    p.position_lab += kin::Vec3(d[0], d[1], d[2]);
    p.lab_from_tool = control::so3_exp(kin::Vec3(d[3], d[4], d[5])) * base_.lab_from_tool;
    return p;
  }
  TargetState target(double) const override { return {kCircleTarget, kin::Vec3::Zero()}; }

 private:
  struct Component {
    double amplitude = 0, omega = 0, phase = 0;
  };
  std::array<std::array<Component, 3>, 6> components_{};
  ArmPose base_;
};

/// The TR394 7 circle, with the target moving: 5 s legs at constant LAB velocities (mm/s)
/// (0,40,0), (0,-40,20), (0,0,-20), (0,0,0), repeated (a closed path). The operator gives the
/// new position and velocity at the start of each leg.
class MovingTarget final : public Scenario {
 public:
  static constexpr double kLeg = 5.0;
  std::string_view name() const override { return "moving-target"; }
  ArmPose arm(double t) const override { return circle_pose(t); }
  TargetState target(double t) const override {
    const double u = std::max(0.0, t);
    const auto k = static_cast<std::size_t>(std::floor(u / kLeg));
    kin::Vec3 p = kCircleTarget;
    for (std::size_t i = 0; i < k % 4; ++i) p += velocity(i) * kLeg;  // start of this leg
    return {p + velocity(k % 4) * (u - static_cast<double>(k) * kLeg), velocity(k % 4)};
  }
  std::vector<TargetEvent> target_events(double duration_s) const override {
    std::vector<TargetEvent> events;
    for (double t = 0; t <= duration_s; t += kLeg) events.push_back({t, target(t)});
    return events;
  }

 private:
  static kin::Vec3 velocity(std::size_t leg) {
    static const std::array<kin::Vec3, 4> kVelocities{kin::Vec3(0, 40, 0), kin::Vec3(0, -40, 20),
                                                      kin::Vec3(0, 0, -20), kin::Vec3(0, 0, 0)};
    return kVelocities[leg];
  }
};

}  // namespace

std::unique_ptr<Scenario> make_scenario(std::string_view name, std::uint64_t seed) {
  if (name == "circle") return std::make_unique<Circle>();
  if (name == "circle-swing") return std::make_unique<CircleSwing>();
  if (name == "sweep-y") return std::make_unique<SweepY>();
  if (name == "sweep-o") return std::make_unique<SweepO>();
  if (name == "step") return std::make_unique<Step>();
  if (name == "random") return std::make_unique<Random>(seed);
  if (name == "moving-target") return std::make_unique<MovingTarget>();
  if (name == "joint-circle") return make_joint_circle(ArmSetup{});
  return make_tracked_scenario(name, seed);  // the tracked targets (tracker.hpp)
}

std::vector<std::string> scenario_names() {
  return {"circle", "circle-swing", "sweep-y",       "sweep-o",
          "step",   "random",       "moving-target", "joint-circle"};
}

}  // namespace gazed::sim
