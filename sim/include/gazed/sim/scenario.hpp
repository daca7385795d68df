#pragma once
// The simulated world's motions: where the arm puts TOOL at each moment, and where the target
// is. Scenario names: circle (TR394 7), circle-swing (the circle with the head turning),
// sweep-y and sweep-o (TR394 8), step, random, moving-target. Every scenario is a pure function of
// time (and of its seed).

#include "gazed/kinematics/loc.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace gazed::sim {

/// The true pose of TOOL: LAB position (mm) and orientation.
struct ArmPose {
  kin::Vec3 position_lab = kin::Vec3::Zero();
  kin::Mat3 lab_from_tool = kin::Mat3::Identity();
};

struct TargetState {
  kin::Vec3 position_lab = kin::Vec3::Zero();  ///< mm
  kin::Vec3 velocity_lab = kin::Vec3::Zero();  ///< mm/s
};

/// What the operator tells the stabilizer (set_target) and when.
struct TargetEvent {
  double t_s = 0;
  TargetState target;
};

class Scenario {
 public:
  virtual ~Scenario() = default;
  virtual std::string_view name() const = 0;
  virtual ArmPose arm(double t_s) const = 0;
  virtual TargetState target(double t_s) const = 0;
  /// The operator's target commands up to duration_s, in time order; the first is at t = 0.
  /// Default: the target at t = 0, once.
  virtual std::vector<TargetEvent> target_events(double duration_s) const;
  /// A motion in joint space (joint-circle): the arm's joint angles at t_s, rad (VAL's
  /// precision points); nullopt for a motion given in LAB (the joints are then solved).
  virtual std::optional<std::array<double, 6>> joints_rad(double) const { return std::nullopt; }
};

/// joint-circle (issue 13): a motion of the arm's joints, J1 and J2 on a circle around the
/// joints that put TOOL at the TR394 circle's centre (amplitudes below, on the circle's period
/// and start ramp), the pose from the arm's DH table; the circle's target.
inline constexpr double kJointCircleJ1Deg = 6.0;
inline constexpr double kJointCircleJ2Deg = 5.0;

/// The scenario of that name, or nullptr for an unknown name (joint-circle with the default
/// arm, sim::ArmSetup{}; make_joint_circle() for another).
std::unique_ptr<Scenario> make_scenario(std::string_view name, std::uint64_t seed);
std::vector<std::string> scenario_names();

/// TR394 7: the circle's centre (also the initial location) and the target.
inline const kin::Loc kCircleCentre = kin::Loc::from_val(1300, -98, 780, -6.4, -90, 0);
inline const kin::Vec3 kCircleTarget{2140, -170, 805};
inline constexpr double kCircleRadiusMm = 150.0;
inline constexpr double kCirclePeriodS = 10.9;
/// circle-swing: the circle while the wrist swings the TOOL's orientation about the LAB vertical
/// (through the TOOL origin) by kSwingAmplitudeDeg sinusoidally, a swing every kSwingPeriodS
/// (a period incommensurate with the circle's), on the circle's clock (it starts at rest).
inline constexpr double kSwingAmplitudeDeg = 4.0;
inline constexpr double kSwingPeriodS = 6.0;
/// TR394 8: the sweeps' start location and far target.
inline const kin::Loc kSweepStart = kin::Loc::from_val(1300, 0, 1000, -6.4, -90, 0);
inline const kin::Vec3 kSweepTarget{11300, -82.55, 1214.3};

/// A back-and-forth motion between lo and hi at constant speed, the reversals blended by a
/// constant deceleration over blend_s (so the extremes are reached exactly, at rest). Starts at
/// lo, at rest, at t = 0. Returns the value and its rate.
struct ValueRate {
  double value;
  double rate;
};
ValueRate smooth_triangle(double t_s, double lo, double hi, double speed, double blend_s);

/// Minimum-jerk interpolation 10 s^3 - 15 s^4 + 6 s^5 of s in [0, 1] (clamped).
double minimum_jerk(double s);

/// The clock of a motion that starts at rest: 0 until t = 0, then d(warped)/dt rises from 0 to
/// 1 over ramp_s along minimum_jerk and stays 1 (so warped = t - ramp_s / 2 after the ramp). A path
/// followed on this clock starts at rest and never goes faster than on the plain clock.
double warped_time(double t_s, double ramp_s);

/// How long the circle, moving-target and random motions take to come up to speed.
inline constexpr double kStartRampS = 1.0;

}  // namespace gazed::sim
