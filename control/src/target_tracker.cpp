#include "gazed/control/target_tracker.hpp"

#include "gazed/control/gaze_rate.hpp"
#include "gazed/control/so3.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gazed::control {

bool TargetTrackerConfig::valid() const {
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  return gains.valid() && depth_gains.valid() && positive(stale_after_s) &&
         std::isfinite(coast_s) && coast_s >= 0 && positive(stop_s) && positive(max_rate_hz) &&
         std::isfinite(burst) && burst >= 1 && std::isfinite(max_future_s) && max_future_s >= 0 &&
         positive(max_age_s) && positive(max_gap_mm);
}

bool pose_at(const PoseHistory& history, const PoseFilter& filter, double t_s,
             kin::Vec3& position_lab, kin::Mat3& lab_from_tool) {
  if (history.empty() || !std::isfinite(t_s)) return false;
  const StampedPose& newest = history.back(0);
  if (t_s >= newest.t_s) {
    // Past the newest sample: the pose filter's prediction (the stabilizer's own view of now).
    if (filter.count() == 0) {
      position_lab = newest.position_lab;
      lab_from_tool = newest.lab_from_tool;
      return true;
    }
    const PoseEstimate e = filter.predict(t_s);
    position_lab = e.position_lab;
    lab_from_tool = e.lab_from_tool;
    return true;
  }
  // The newest sample before t_s, and the one after it.
  for (std::size_t age = 1; age < history.size(); ++age) {
    const StampedPose& a = history.back(age);
    if (a.t_s > t_s) continue;
    const StampedPose& b = history.back(age - 1);
    const double s = (t_s - a.t_s) / (b.t_s - a.t_s);
    position_lab = a.position_lab + s * (b.position_lab - a.position_lab);
    // The geodesic from a's orientation to b's: exp(s log(R_b R_a^T)) R_a.
    lab_from_tool =
        so3_exp(s * so3_log(b.lab_from_tool * a.lab_from_tool.transpose())) * a.lab_from_tool;
    return true;
  }
  return false;  // before the oldest sample held
}

double earliest_known_s(const HeadPast& past) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (past.history.empty()) return kInf;
  double t = past.history.back(past.history.size() - 1).t_s;
  for (const AxisModel* a : past.axes) {
    if (!a->known()) return kInf;
    t = std::max(t, a->first_knot_s());
  }
  return t;
}

PlacedPixels place_pixels(const HeadPast& past, double t_image_s, const kin::Vec2& left,
                          const kin::Vec2& right) {
  PlacedPixels out;
  kin::Vec3 position;
  kin::Mat3 rotation;
  if (!pose_at(past.history, past.filter, t_image_s, position, rotation)) return out;
  for (const AxisModel* a : past.axes)
    if (!a->known()) return out;
  const kin::Loc loc = loc_from_pose(position, rotation);
  const kin::HeadAngles angles{past.axes[0]->angle_at(t_image_s), past.axes[1]->angle_at(t_image_s),
                               past.axes[2]->angle_at(t_image_s)};
  const kin::CameraIntrinsics& cam = past.head.geometry().camera;
  // TR259 12 (Duda and Hart): the midpoint of the shortest segment between the two rays.
  const kin::StereoView l{past.head.lab_from_camera(loc, angles, kin::Side::left), left};
  const kin::StereoView r{past.head.lab_from_camera(loc, angles, kin::Side::right), right};
  out.stereo = kin::triangulate_midpoint(cam, l, r);
  out.placed = true;
  if (!out.stereo.ok()) return out;
  // Both rays must meet in front of both cameras.
  for (const kin::StereoView* v : {&l, &r})
    if (!((kin::rigid_inverse(v->lab_from_camera) * out.stereo.point_lab).z() > 0))
      out.stereo.status = kin::StereoStatus::degenerate;
  return out;
}

void TargetTracker::set_config(const TargetTrackerConfig& config) {
  config_ = config;
  lateral_.set_gains(config.gains);
  depth_.set_gains(config.depth_gains);
}

void TargetTracker::reset() {
  lateral_.reset();
  depth_.reset();
  tokens_started_ = false;
}

ObservationVerdict TargetTracker::refuse(ObservationVerdict why) {
  ++counts_[static_cast<std::size_t>(why)];
  return why;
}

ObservationVerdict TargetTracker::check_time(double t_image_s, double t_now_s, double earliest_s) {
  using V = ObservationVerdict;
  if (!std::isfinite(t_image_s) || !std::isfinite(t_now_s)) return refuse(V::non_finite);
  if (t_image_s > t_now_s + config_.max_future_s) return refuse(V::from_future);
  if (t_image_s < earliest_s || t_image_s < t_now_s - config_.max_age_s)
    return refuse(V::older_than_history);
  if (active()) {
    const PointEstimate& s = lateral_.state();
    const double t_last = config_.compensate_latency ? s.t_s : last_image_s_;
    if (!(t_image_s > t_last)) return refuse(V::out_of_order);
    const double t_filter = config_.compensate_latency ? t_image_s : t_now_s;
    if (t_image_s - t_last < kMinUpdateIntervalS || t_filter - s.t_s < kMinUpdateIntervalS)
      return refuse(V::too_fast);
  }
  // The rate: a bucket of `burst` observations refilled at max_rate_hz.
  if (!tokens_started_) {
    tokens_ = config_.burst;
    tokens_t_s_ = t_now_s;
    tokens_started_ = true;
  }
  tokens_ =
      std::min(config_.burst, tokens_ + std::max(0.0, t_now_s - tokens_t_s_) * config_.max_rate_hz);
  tokens_t_s_ = std::max(tokens_t_s_, t_now_s);
  if (tokens_ < 1.0) return refuse(V::too_fast);
  tokens_ -= 1.0;
  return V::accepted;
}

ObservationVerdict TargetTracker::accept(double t_image_s, const kin::Vec3& point_lab,
                                         double t_now_s, const kin::Vec3& eye_lab) {
  if (!point_lab.allFinite() || !eye_lab.allFinite()) return refuse(ObservationVerdict::non_finite);
  const double t = config_.compensate_latency ? t_image_s : t_now_s;
  // The sight frame: x from the head to the target, y horizontal (LAB z up), z completing; it
  // turns with the line of sight, the estimate carried over into each new frame (both filters
  // then hold the combined estimate: a change of coordinates, the LAB estimate unchanged).
  const kin::Vec3 sight = point_lab - eye_lab;
  kin::Vec3 x = sight.norm() > 1.0 ? kin::Vec3(sight.normalized()) : kin::Vec3::UnitX();
  kin::Vec3 y = kin::Vec3::UnitZ().cross(x);
  if (y.norm() < 1e-6) y = kin::Vec3::UnitY();
  y.normalize();
  kin::Mat3 frame;
  frame.col(0) = x;
  frame.col(1) = y;
  frame.col(2) = x.cross(y);
  if (active()) {
    const PointEstimate lab = predict(lateral_.state().t_s);  // the state itself, in LAB
    const kin::Mat3 to = frame.transpose();
    const PointEstimate moved{lab.t_s, to * lab.position_lab, to * lab.velocity_lab,
                              to * lab.acceleration_lab, to * lab.jerk_lab};
    lateral_.replace_state(moved);
    depth_.replace_state(moved);
  }
  lab_from_sight_ = frame;
  const kin::Vec3 in_sight = lab_from_sight_.transpose() * point_lab;
  if (!lateral_.update(t, in_sight)) return refuse(ObservationVerdict::too_fast);
  depth_.update(t, in_sight);  // the same times: it accepts whatever the other did
  last_arrival_s_ = t_now_s;
  last_image_s_ = t_image_s;
  ++counts_[static_cast<std::size_t>(ObservationVerdict::accepted)];
  return ObservationVerdict::accepted;
}

bool TargetTracker::stale(double t_now_s) const {
  return active() && t_now_s - last_arrival_s_ > config_.stale_after_s;
}

PointEstimate TargetTracker::predict(double t_s) const {
  PointEstimate e = lateral_.predict(t_s);
  const PointEstimate d = depth_.predict(t_s);
  e.position_lab.x() = d.position_lab.x();
  e.velocity_lab.x() = d.velocity_lab.x();
  e.acceleration_lab.x() = d.acceleration_lab.x();
  e.jerk_lab.x() = d.jerk_lab.x();
  const kin::Mat3& r = lab_from_sight_;
  return PointEstimate{t_s, r * e.position_lab, r * e.velocity_lab, r * e.acceleration_lab,
                       r * e.jerk_lab};
}

PointEstimate TargetTracker::estimate_at(double t_s) const {
  const double t_coast = lateral_.state().t_s + config_.coast_s;
  if (t_s <= t_coast) return predict(t_s);
  // The stream has stopped (or paused): from the end of the coast the target decelerates
  // uniformly to rest over stop_s and stays there, held at its last estimate.
  const PointEstimate c = predict(t_coast);
  const double stop = config_.stop_s;
  const double u = std::min(t_s - t_coast, stop);
  PointEstimate e;
  e.t_s = t_s;
  e.position_lab = c.position_lab + c.velocity_lab * (u - u * u / (2.0 * stop));
  e.velocity_lab = c.velocity_lab * (1.0 - u / stop);
  e.acceleration_lab = u < stop ? kin::Vec3(-c.velocity_lab / stop) : kin::Vec3::Zero();
  return e;
}

std::uint64_t TargetTracker::refused() const {
  std::uint64_t n = 0;
  for (std::size_t i = 1; i < counts_.size(); ++i) n += counts_[i];
  return n;
}

}  // namespace gazed::control
