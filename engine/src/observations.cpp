// The target stream (observations.hpp): each observation checked and placed by the tracker
// (control/target_tracker.hpp), the stabilizer's target moved to the tracker's estimate at
// every VAL sample (Engine::track_target, from handle_frame).

#include "gazed/engine/observations.hpp"

#include "gazed/engine/engine.hpp"

#include <cmath>
#include <limits>

namespace gazed::engine {

control::TargetTrackerConfig tracker_config(const config::Config& c) {
  const config::TrackerConfig& t = c.tracker;
  control::TargetTrackerConfig o;
  o.gains = control::PointGains::fading_memory(t.filter_theta, t.filter_degree);
  o.depth_gains = control::PointGains::fading_memory(t.depth_theta, t.filter_degree);
  o.stale_after_s = t.stale_after_ms / 1000.0;
  o.coast_s = t.coast_ms / 1000.0;
  o.stop_s = t.stop_ms / 1000.0;
  o.max_rate_hz = t.max_rate_hz;
  o.burst = t.burst;
  o.max_future_s = t.max_future_ms / 1000.0;
  o.max_age_s = t.max_age_ms / 1000.0;
  o.max_gap_mm = t.max_gap_mm;
  o.compensate_latency = t.compensate_latency;
  return o;
}

namespace {

Reply judged(control::ObservationVerdict v, ObservationReply o) {
  Reply r;
  o.verdict = v;
  r.ok = v == control::ObservationVerdict::accepted;
  if (!r.ok) r.error = std::string("observe refused: ") + control::to_string(v);
  r.observation = o;
  return r;
}

}  // namespace

Reply Engine::run(const Observe& c, double t_s) {
  using V = control::ObservationVerdict;
  if (c.lab_mm.has_value() == c.pixels.has_value()) {
    Reply r;
    r.error = kBadObservation;
    return r;
  }
  ObservationReply o;
  const bool finite =
      c.lab_mm ? c.lab_mm->allFinite() : (*c.pixels)[0].allFinite() && (*c.pixels)[1].allFinite();
  if (!finite || !std::isfinite(c.t_us)) return judged(tracker_.refuse(V::non_finite), o);
  const double t_image = c.t_us / 1e6;
  const control::Stabilizer& st = stabilizer_;
  const control::HeadPast past{head_,
                               st.history(),
                               st.filter(),
                               {&st.axis_model(kin::Axis::tilt), &st.axis_model(kin::Axis::left),
                                &st.axis_model(kin::Axis::right)}};
  // A LAB point needs no pose; pixels need the camera poses of their moment.
  const double earliest =
      c.pixels ? control::earliest_known_s(past) : -std::numeric_limits<double>::infinity();
  if (const V v = tracker_.check_time(t_image, t_s, earliest); v != V::accepted)
    return judged(v, o);
  kin::Vec3 point;
  if (c.lab_mm) {
    point = *c.lab_mm;
  } else {
    const control::PlacedPixels placed =
        control::place_pixels(past, t_image, (*c.pixels)[0], (*c.pixels)[1]);
    if (!placed.placed || !placed.stereo.ok())
      return judged(tracker_.refuse(placed.stereo.status == kin::StereoStatus::non_finite_input
                                        ? V::non_finite
                                        : V::no_stereo),
                    o);
    o.point_lab_mm = placed.stereo.point_lab;
    o.gap_mm = placed.stereo.gap_mm;
    if (!(placed.stereo.gap_mm <= tracker_.config().max_gap_mm))
      return judged(tracker_.refuse(V::gap_too_large), o);
    point = placed.stereo.point_lab;
    last_gap_mm_ = placed.stereo.gap_mm;
  }
  o.point_lab_mm = point;
  const bool starts = !tracker_.active() || tracker_.stale(t_s);
  // The sight frame's origin: between the eyes, at the newest pose (the TOOL origin before any).
  kin::Vec3 eye = kin::Vec3::Zero();
  if (const auto& last = gate_.last())
    eye = 0.5 * (head_.lab_from_eye(last->loc, kin::Side::left).translation() +
                 head_.lab_from_eye(last->loc, kin::Side::right).translation());
  const V v = tracker_.accept(t_image, point, t_s, eye);
  if (v != V::accepted) return judged(v, o);
  stale_logged_ = false;
  if (starts) {
    // A new track (or one resumed after a stale stream): followed from here, or slewed to
    // when the head is far from it (Supervisor::retarget).
    log_.info("tracking a streamed target");
    track_target(t_s);
    supervisor_.retarget(t_s, false);
    pump(t_s);
  }
  return judged(v, o);
}

void Engine::track_target(double t_s) {
  if (!tracker_.active()) return;
  const control::PointEstimate e = tracker_.estimate_at(t_s);
  stabilizer_.set_target(e.position_lab, e.velocity_lab, t_s, e.acceleration_lab);
  if (!stale_logged_ && tracker_.stale(t_s)) {
    stale_logged_ = true;
    log_.warn("target_stale: no observation for " + std::to_string(config_.tracker.stale_after_ms) +
              " ms; the target is held at its last estimate");
  }
}

TrackerStatus Engine::tracker_status(double t_s) const {
  TrackerStatus s;
  s.tracking = tracker_.active();
  s.target_stale = tracker_.stale(t_s);
  if (s.tracking) s.since_last_ms = (t_s - tracker_.last_arrival_s()) * 1000.0;
  s.counts = tracker_.counts();
  s.last_gap_mm = last_gap_mm_;
  return s;
}

}  // namespace gazed::engine
