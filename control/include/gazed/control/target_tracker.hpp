#pragma once
// A target that moves on its own, seen by an image tracker (issue 14): observations, each a LAB
// point or a pixel in each camera taken at a known past moment, in; the target's estimated
// motion, predicted to any moment, out. Pure: time passed in, no allocation after construction,
// no exceptions (docs/stabilization.md "Tracked targets").
//
//   observation (t_image) -> checks (finite, not from the future, within the history, in
//     order, within the rate) -> [pixels: the camera poses at t_image (arm pose interpolated
//     from the VAL history, motor angles from the axis models' command and read-back history)
//     -> TR259 12 midpoint stereo, its gap the quality] -> PointFilter (estimator.hpp)
//     -> estimate_at(t): constant-acceleration prediction, then coasting to rest when the
//        stream stops.

#include "gazed/common/enum_names.hpp"
#include "gazed/control/axis_model.hpp"
#include "gazed/control/estimator.hpp"
#include "gazed/control/history.hpp"
#include "gazed/control/not_set.hpp"
#include "gazed/kinematics/camera.hpp"
#include "gazed/kinematics/head.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace gazed::control {

/// What became of one observation. Every verdict but `accepted` leaves the tracker unchanged.
enum class ObservationVerdict : std::uint8_t {
  accepted,
  non_finite,          ///< a time, a coordinate or a pixel is not a finite number
  from_future,         ///< taken after now (beyond the clock tolerance)
  older_than_history,  ///< taken before the pose and motor history held (or beyond max_age)
  out_of_order,        ///< not after the last accepted observation's image time
  too_fast,            ///< beyond the rate limit (or within 1 ms of the last accepted)
  gap_too_large,       ///< the two viewing rays pass farther apart than max_gap_mm
  no_stereo,           ///< the rays are parallel, the point is behind a camera, or no pose yet
};
inline constexpr std::size_t kObservationVerdicts = 8;
constexpr auto enum_names(ObservationVerdict) {
  return common::make_enum_names<ObservationVerdict>({"accepted", "non_finite", "from_future",
                                                      "older_than_history", "out_of_order",
                                                      "too_fast", "gap_too_large", "no_stereo"});
}
constexpr const char* to_string(ObservationVerdict v) { return common::enum_c_str(v, "unknown"); }

/// The tracker's settings: tracker.* of config's parameter table (engine's binding). Unset
/// (NaN) fields fail check().
struct TargetTrackerConfig {
  /// The point filters, in the sight frame (its first axis from the head to the target where
  /// the track began): across the line of sight, where a pixel's noise is a fraction of a
  /// millimetre and the gaze is most sensitive (tracker.filter_theta, filter_degree) ...
  PointGains gains;
  /// ... and along it, where stereo's depth noise is ten times larger and the gaze twenty
  /// times less sensitive (tracker.depth_theta).
  PointGains depth_gains;
  double stale_after_s = kNotSet;  ///< no observation for this long: the target is stale
  double coast_s = kNotSet;        ///< predicted at full motion this long past the last image
  double stop_s = kNotSet;         ///< then decelerated uniformly to rest over this long
  double max_rate_hz = kNotSet;    ///< sustained observations per second accepted
  double burst = kNotSet;          ///< observations accepted at once above the rate (>= 1)
  double max_future_s = kNotSet;   ///< clock tolerance for an image time after now
  double max_age_s = kNotSet;      ///< an image older than this is refused
  double max_gap_mm = kNotSet;     ///< stereo rays farther apart: refused
  bool compensate_latency = true;  ///< false: an observation counts as of its arrival
  bool valid() const;
};

/// The head's past as the tracker needs it to place a pixel observation: the VAL history and
/// the pose filter (past the newest sample), the axis models, the head's geometry.
struct HeadPast {
  const kin::HeadModel& head;
  const PoseHistory& history;
  const PoseFilter& filter;
  std::array<const AxisModel*, 3> axes;  ///< tilt, left, right
};

/// The arm's pose at t_s: interpolated between the two VAL samples around it (position
/// linearly, orientation along the geodesic), or the pose filter's prediction past the newest.
/// False when t_s is before the oldest sample held or the history is empty.
bool pose_at(const PoseHistory& history, const PoseFilter& filter, double t_s,
             kin::Vec3& position_lab, kin::Mat3& lab_from_tool);

/// The earliest moment whose camera poses the past can give (the oldest VAL sample and the
/// oldest knot of every axis model); +inf when it gives none.
double earliest_known_s(const HeadPast& past);

/// A pixel pair placed in LAB at the moment it was taken (TR259 11-12 through the camera poses
/// of that moment).
struct PlacedPixels {
  kin::StereoResult stereo;
  bool placed = false;  ///< false: no pose at that moment
};
PlacedPixels place_pixels(const HeadPast& past, double t_image_s, const kin::Vec2& left,
                          const kin::Vec2& right);

class TargetTracker {
 public:
  explicit TargetTracker(const TargetTrackerConfig& config)
      : config_(config), lateral_(config.gains), depth_(config.depth_gains) {}

  const TargetTrackerConfig& config() const { return config_; }
  /// New settings (a reload); the track is kept, new gains from the next observation.
  void set_config(const TargetTrackerConfig& config);
  /// Forgets the track (the operator set a fixed target); the counts stay.
  void reset();

  /// The checks before any geometry: finite times, not from the future, not older than
  /// `earliest_s` nor max_age, in order, within the rate. Counts a refusal; does not count an
  /// accepted one (accept() does).
  ObservationVerdict check_time(double t_image_s, double t_now_s, double earliest_s);
  /// Takes a LAB point seen at t_image_s (after check_time said accepted): the filters are
  /// updated. With compensate_latency false the point counts as seen at t_now_s. `eye_lab`:
  /// where the head is (the sight frame's origin when a track begins).
  ObservationVerdict accept(double t_image_s, const kin::Vec3& point_lab, double t_now_s,
                            const kin::Vec3& eye_lab);
  /// Counts a refusal decided outside (non-finite coordinates, the stereo's verdicts).
  ObservationVerdict refuse(ObservationVerdict why);

  /// An observation has been accepted since construction or reset().
  bool active() const { return lateral_.count() > 0; }
  /// Active and no observation accepted for stale_after_s.
  bool stale(double t_now_s) const;
  /// The target at t_s: the filter's prediction up to coast_s past the last image, then a
  /// uniform deceleration to rest over stop_s, then at rest. Precondition active().
  PointEstimate estimate_at(double t_s) const;

  const std::array<std::uint64_t, kObservationVerdicts>& counts() const { return counts_; }
  std::uint64_t refused() const;
  /// When the last accepted observation arrived (host time), s.
  double last_arrival_s() const { return last_arrival_s_; }
  /// The sight frame's axes in LAB (columns: along the line of sight, then across it).
  const kin::Mat3& lab_from_sight() const { return lab_from_sight_; }

 private:
  TargetTrackerConfig config_;
  PointFilter lateral_;  // in sight coordinates; its y and z are taken
  PointFilter depth_;    // its x is taken
  kin::Mat3 lab_from_sight_ = kin::Mat3::Identity();
  /// Both filters' prediction at t_s, combined, in LAB.
  PointEstimate predict(double t_s) const;
  std::array<std::uint64_t, kObservationVerdicts> counts_{};
  double last_arrival_s_ = 0;
  double last_image_s_ = 0;
  double tokens_ = 0;
  double tokens_t_s_ = 0;
  bool tokens_started_ = false;
};

}  // namespace gazed::control
