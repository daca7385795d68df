#pragma once
// The sample gate (docs/daemon.md "Line noise"): plausibility checks on stamped VAL locations
// before they reach the stabilizer. A frame that passed the codec's checks may still carry a
// digit flipped by line noise; these catch the ones no arm could have made. Pure math on
// locations and stamps: no allocation, no exceptions.

#include "gazed/control/estimator.hpp"
#include "gazed/kinematics/loc.hpp"

#include <array>
#include <cstdint>
#include <optional>

namespace gazed::control {

/// The speed gate: a sample that moved the arm faster than this since the previous accepted
/// one is refused, up to kImplausibleRun times in a row (then the arm really is elsewhere and
/// the sample is taken). A digit flipped in the tens or hundreds of a coordinate is caught;
/// the arm of TR394's experiments moves at about 100 mm/s and a Puma at most about 1 m/s.
inline constexpr double kMaxArmSpeedMmS = 1000.0;
inline constexpr double kMaxArmRateDegS = 180.0;
inline constexpr double kGateSlackMm = 2.0;
inline constexpr double kGateSlackDeg = 0.5;
inline constexpr int kImplausibleRun = 3;
/// Whether going from `a` (at t_a) to `b` (at t_b) is beyond the speed gate.
bool implausible_motion(const kin::Loc& a, double t_a, const kin::Loc& b, double t_b);

/// The acceleration gate: the arm cannot change its velocity faster than these. A digit
/// flipped in the units of an angle (`T 0.0` -> `T 4.0`) keeps the frame valid and slower
/// than kMaxArmRateDegS, but it is a jump of the angular velocity no arm makes in one sample
/// interval. The new sample is compared with the straight-line extrapolation of the two
/// accepted samples before it; the residual allowed is the one a constant acceleration at the
/// limit leaves, a (t2 - t1)(t2 - t0) / 2, plus the slack of VAL's one decimal (each of the
/// three samples off by up to 0.05). The limits are twice the fastest reversal of the
/// simulator's scenarios (sweep-y: 1000 mm/s reversed in 0.2 s, 10 m/s^2; sweep-o: 5.73 deg/s
/// in 0.2 s, 57 deg/s^2) and above what the lab's Puma does carrying the head; a real, faster
/// move is refused at most kImplausibleRun - 1 times.
inline constexpr double kMaxArmAccelMmS2 = 20000.0;
inline constexpr double kMaxArmAngularAccelDegS2 = 360.0;
inline constexpr double kAccelSlackMm = 0.5;
inline constexpr double kAccelSlackDeg = 0.3;
/// How far a host stamp may be off the frame's true time (a busy host reads late; found by
/// bench_latency at 100 Hz): each of the three stamps off by this moves the extrapolation by
/// the speed times it, (2 + 2 dt2/dt1) times in all.
inline constexpr double kStampJitterS = 0.005;
/// Whether `b` at t2 departs from the extrapolation of `a0` (t0) and `a1` (t1) by more than
/// the acceleration limits allow. False when the times are not increasing.
bool implausible_acceleration(const kin::Loc& a0, double t0, const kin::Loc& a1, double t1,
                              const kin::Loc& b, double t2);

/// A sample the gate took: its stamp (host time, s), its age (how long before the stamp VAL
/// took the pose: control::PoseSample's age_s) and location.
struct GatedSample {
  double t_s = 0;
  double age_s = 0;
  kin::Loc loc;
  double pose_t_s() const { return t_s - age_s; }
};

/// The residual gate (issue 15, "frames that lie"): a digit flipped into another digit keeps a
/// frame valid and, in the units and tens of a millimetre or the tenths of a degree, within
/// both gates above, yet moves the gaze by up to degrees at the arm's reach. Such a sample is
/// judged by what it would do: its residual against the pose filter's prediction for its
/// moment, in the gaze error it would cause (gaze_deg). One beyond the bound, whose residual
/// also jumps from the last sample's by more than the bound (a filter that lags a real
/// manoeuvre leaves residuals that grow smoothly), is held, not stepped, until the next sample
/// says which it was (one sample of delay, affordable):
/// the next one agrees with the old prediction -> the held one lied and is refused; the next
/// one is predicted better by the filter that took the held one -> the motion really changed
/// and both are stepped, in order.
///
/// The bound adapts to the line's noise: kResidualSigmas times the RMS residual of the samples
/// taken (a running mean of the squares over about kResidualMemory samples), never below the
/// configured floor (stabilization.residual_gate_deg; 0 turns the residual gate off).
inline constexpr double kResidualSigmas = 5.0;
inline constexpr double kResidualMemory = 16.0;
/// The filter predicts well only once its track has settled (estimator.cpp's start of track):
/// the residual gate judges from this many filtered samples on.
inline constexpr std::size_t kResidualMinTrack = 8;
/// The least lever of position residuals: a target nearer the head than this is judged as if
/// it were this far (mm).
inline constexpr double kMinLeverMm = 200.0;

/// A measured pose's departure from a predicted one: the position (LAB, mm) and the turn
/// (LAB rotation vector log(R_measured R_predicted^T), rad).
struct PoseResidual {
  kin::Vec3 position_mm = kin::Vec3::Zero();
  kin::Vec3 rotation_rad = kin::Vec3::Zero();
  PoseResidual operator-(const PoseResidual& o) const {
    return {position_mm - o.position_mm, rotation_rad - o.rotation_rad};
  }
};
PoseResidual pose_residual(const PoseEstimate& predicted, const kin::Loc& measured);
/// The gaze error a residual would cause, at most, deg: its position seen from `lever_mm` away
/// (the target's distance, at least kMinLeverMm) plus its turn (a turn about the line of sight
/// moves the gaze less: an upper bound).
double gaze_deg(const PoseResidual& residual, double lever_mm);

/// The residual gate's inputs for one sample: the filter the accepted samples feed (judged only
/// while it is current: updated last with the last accepted sample, kResidualMinTrack samples
/// in), the lever (the target's distance, mm) and the floor of the bound (deg; 0: off).
struct ResidualCheck {
  const PoseFilter* filter = nullptr;
  double lever_mm = 1000.0;
  double floor_deg = 0.0;
};

/// The gate's state: the two last accepted samples, a held one, and the run of refusals.
class SampleGate {
 public:
  enum class Verdict : std::uint8_t {
    accepted,
    too_fast,    ///< refused by the speed gate
    too_sudden,  ///< refused by the acceleration gate
    held,        ///< beyond the residual bound: judged with the next sample
  };

  /// What one admit() decided: the new sample's verdict, whether a held sample was refused
  /// (it lied), and the samples to step, in order: none, the new one, or the held one and the
  /// new one.
  struct Admission {
    Verdict verdict = Verdict::accepted;
    bool refused_held = false;
    std::array<GatedSample, 2> release{};
    std::uint8_t count = 0;
  };

  /// Judges `loc` stamped t_s against the last accepted samples: speed against the last,
  /// acceleration against the two last. A sample restart_gap_s or more after the last
  /// accepted one is judged by nothing (the history starts again). The kImplausibleRun-th
  /// refusal in a row is taken (the arm really is there) and restarts the history.
  Verdict admit(const kin::Loc& loc, double t_s, double restart_gap_s) {
    return admit(GatedSample{t_s, 0.0, loc}, restart_gap_s, ResidualCheck{}).verdict;
  }
  /// The same, then the residual gate when `check` has a filter and a floor above 0.
  Admission admit(const GatedSample& sample, double restart_gap_s, const ResidualCheck& check);

  /// The last accepted sample (none before the first).
  const std::optional<GatedSample>& last() const { return last_; }
  std::uint64_t accepted() const { return accepted_; }
  std::uint64_t refused_too_fast() const { return refused_too_fast_; }
  std::uint64_t refused_too_sudden() const { return refused_too_sudden_; }
  /// Held samples the next one showed to be lies.
  std::uint64_t refused_inconsistent() const { return refused_inconsistent_; }
  /// Held samples the next one confirmed (stepped one sample late).
  std::uint64_t confirmed_late() const { return confirmed_late_; }
  /// The residual bound in force, deg (0 before the residual gate has judged).
  double residual_bound_deg() const { return bound_deg_; }

 private:
  void take(const GatedSample& s, const PoseResidual& innovation);
  /// The bound for the floor and the running residual scale.
  double bound(double floor_deg) const;
  /// A residual of a sample taken, into the running scale.
  void note(double residual_deg);

  std::optional<GatedSample> last_;
  /// The accepted sample before last_ (the acceleration gate's second point); empty after a
  /// restart gap or a sample taken because the gate refused kImplausibleRun in a row.
  std::optional<GatedSample> previous_;
  std::optional<GatedSample> held_;
  PoseResidual held_residual_;  ///< held_'s residual against the filter when it was held
  /// The residual of last_ against the prediction it was judged by (zero when not judged).
  PoseResidual innovation_;
  int consecutive_refusals_ = 0;
  int consecutive_held_ = 0;
  double mean_square_deg2_ = 0;  ///< running mean of the squared residuals taken
  double bound_deg_ = 0;
  std::uint64_t accepted_ = 0;
  std::uint64_t refused_too_fast_ = 0;
  std::uint64_t refused_too_sudden_ = 0;
  std::uint64_t refused_inconsistent_ = 0;
  std::uint64_t confirmed_late_ = 0;
};

}  // namespace gazed::control
