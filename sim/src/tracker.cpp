#include "gazed/sim/tracker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gazed::sim {

namespace {
constexpr double kG = 9806.65;  // mm/s^2
/// A stream of the feed's seed of its own.
constexpr std::uint64_t kTrackerStream = 0x747261636b6572ULL;
}  // namespace

TargetState Pendulum::at(double t_s) const {
  const double w = 2.0 * kin::kPi / period_s;
  const double length = kG * period_s * period_s / (4.0 * kin::kPi * kin::kPi);
  const double theta0 = std::asin(amplitude_mm / length);
  const double theta = theta0 * std::sin(w * t_s), rate = theta0 * w * std::cos(w * t_s);
  TargetState s;
  s.position_lab =
      centre + kin::Vec3(0.0, length * std::sin(theta), length * (1.0 - std::cos(theta)));
  s.velocity_lab = kin::Vec3(0.0, length * std::cos(theta) * rate, length * std::sin(theta) * rate);
  return s;
}

Wander::Wander(std::uint64_t seed, kin::Vec3 centre) : centre_(centre) {
  Rng rng = Rng::derived(seed, kTrackerStream + 1);
  // Across the line of sight (y, z) more than along it (x).
  constexpr std::array<double, 3> kReachMm{60, 100, 60};
  for (std::size_t axis = 0; axis < 3; ++axis)
    for (Wave& w : waves_[axis])
      w = Wave{kReachMm[axis] / 3.0 * rng.uniform(0.5, 1.0),
               2.0 * kin::kPi * rng.uniform(0.05, 0.35), rng.uniform(0.0, 2.0 * kin::kPi)};
}

TargetState Wander::at(double t_s) const {
  TargetState s;
  s.position_lab = centre_;
  for (std::size_t axis = 0; axis < 3; ++axis)
    for (const Wave& w : waves_[axis]) {
      const auto i = static_cast<Eigen::Index>(axis);
      // Each wave starts at zero (sin(phase) subtracted): the path starts at the centre.
      s.position_lab[i] += w.amplitude_mm * (std::sin(w.omega * t_s + w.phase) - std::sin(w.phase));
      s.velocity_lab[i] += w.amplitude_mm * w.omega * std::cos(w.omega * t_s + w.phase);
    }
  return s;
}

namespace {

/// TR394 7's circle (make_scenario's "circle") for the arm, a target of its own.
template <class Motion>
class Tracked final : public Scenario {
 public:
  Tracked(std::string_view name, std::unique_ptr<Scenario> arm, Motion motion)
      : name_(name), arm_(std::move(arm)), motion_(std::move(motion)) {}
  std::string_view name() const override { return name_; }
  ArmPose arm(double t_s) const override { return arm_->arm(t_s); }
  TargetState target(double t_s) const override { return motion_.at(t_s); }

 private:
  std::string_view name_;
  std::unique_ptr<Scenario> arm_;
  Motion motion_;
};

}  // namespace

std::unique_ptr<Scenario> make_tracked_scenario(std::string_view name, std::uint64_t seed) {
  if (name == "circle-pendulum")
    return std::make_unique<Tracked<Pendulum>>("circle-pendulum", make_scenario("circle", seed),
                                               Pendulum{});
  if (name == "circle-wander")
    return std::make_unique<Tracked<Wander>>("circle-wander", make_scenario("circle", seed),
                                             Wander(seed));
  return nullptr;
}

std::vector<std::string> tracked_scenario_names() { return {"circle-pendulum", "circle-wander"}; }

TrackerFeed::TrackerFeed(const TrackerFeedConfig& config, const kin::HeadModel& true_head)
    : config_(config),
      head_(true_head),
      rng_(Rng::derived(config.seed, kTrackerStream)),
      next_frame_s_(config.start_s) {}

double TrackerFeed::next_event_s() const {
  double t =
      next_frame_s_ < config_.stop_s ? next_frame_s_ : std::numeric_limits<double>::infinity();
  if (!queue_.empty()) t = std::min(t, queue_.front().t_arrival_s);
  return t;
}

void TrackerFeed::take_frame(double t_s, const kin::Loc& loc, const kin::HeadAngles& angles,
                             const kin::Vec3& target) {
  ++index_;
  next_frame_s_ = config_.start_s + static_cast<double>(index_) / config_.rate_hz;
  ++frames_;
  // Every draw is made for every frame, so that a drop does not shift the others' noise.
  const double drop = rng_.uniform();
  const double late = rng_.uniform(-config_.jitter_s, config_.jitter_s);
  std::array<double, 3> noise{};
  for (double& n : noise) n = rng_.gaussian();
  const double noise_right_u = rng_.gaussian();
  if (drop < config_.drop_prob) {
    ++dropped_;
    return;
  }
  TrackerObservation o;
  o.t_image_s = t_s;
  // The tracker delivers in order: a frame never overtakes the one before it.
  o.t_arrival_s = std::max(last_arrival_s_, t_s + config_.latency_s + late);
  if (config_.pixels) {
    // TR259 11: P(norm(C T x)) through each true camera, then the tracker's pixel noise.
    std::array<kin::Vec2, 2> px;
    const kin::CameraIntrinsics& cam = head_.geometry().camera;
    for (std::size_t side = 0; side < 2; ++side) {
      const kin::Side s = side == 0 ? kin::Side::left : kin::Side::right;
      const kin::Pixel p = kin::project(cam, head_.lab_from_camera(loc, angles, s), target);
      if (!p.in_front) {
        ++out_of_view_;
        return;
      }
      px[side] = p.xy;
    }
    const double sigma = config_.pixel_noise_px;
    // The shared tilt keeps both images of a point on one row: v's noise is each camera's own.
    px[0] += sigma * kin::Vec2(noise[0], noise[1]);
    px[1] += sigma * kin::Vec2(noise_right_u, noise[2]);
    o.pixels = px;
  } else {
    o.lab_mm = target + config_.lab_noise_mm * kin::Vec3(noise[0], noise[1], noise[2]);
  }
  last_arrival_s_ = o.t_arrival_s;
  queue_.push_back(o);
}

std::vector<TrackerObservation> TrackerFeed::take_arrived(double t_s) {
  std::vector<TrackerObservation> out;
  while (!queue_.empty() && queue_.front().t_arrival_s <= t_s) {
    out.push_back(queue_.front());
    queue_.pop_front();
  }
  return out;
}

}  // namespace gazed::sim
