#pragma once
// The sample gate (docs/daemon.md "Line noise"): plausibility checks on stamped VAL locations
// before they reach the stabilizer. A frame that passed the codec's checks may still carry a
// digit flipped by line noise; these catch the ones no arm could have made. Pure math on
// locations and stamps: no allocation, no exceptions.

#include "gazed/kinematics/loc.hpp"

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

/// A sample the gate took: its stamp (host time, s) and location.
struct GatedSample {
  double t_s = 0;
  kin::Loc loc;
};

/// The gate's state: the two last accepted samples and the run of refusals.
class SampleGate {
 public:
  enum class Verdict : std::uint8_t {
    accepted,
    too_fast,    ///< refused by the speed gate
    too_sudden,  ///< refused by the acceleration gate
  };

  /// Judges `loc` stamped t_s against the last accepted samples: speed against the last,
  /// acceleration against the two last. A sample restart_gap_s or more after the last
  /// accepted one is judged by nothing (the history starts again). The kImplausibleRun-th
  /// refusal in a row is taken (the arm really is there) and restarts the history.
  Verdict admit(const kin::Loc& loc, double t_s, double restart_gap_s);

  /// The last accepted sample (none before the first).
  const std::optional<GatedSample>& last() const { return last_; }
  std::uint64_t accepted() const { return accepted_; }
  std::uint64_t refused_too_fast() const { return refused_too_fast_; }
  std::uint64_t refused_too_sudden() const { return refused_too_sudden_; }

 private:
  std::optional<GatedSample> last_;
  /// The accepted sample before last_ (the acceleration gate's second point); empty after a
  /// restart gap or a sample taken because the gate refused kImplausibleRun in a row.
  std::optional<GatedSample> previous_;
  int consecutive_refusals_ = 0;
  std::uint64_t accepted_ = 0;
  std::uint64_t refused_too_fast_ = 0;
  std::uint64_t refused_too_sudden_ = 0;
};

}  // namespace gazed::control
