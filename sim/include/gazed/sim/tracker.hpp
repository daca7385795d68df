#pragma once
// The simulator plays an image tracker (issue 14): a target that moves on its own, seen through
// the true cameras (true arm pose, true motor angles; TR259 11's camera model with PhysPixel)
// as a pixel in each camera, or as a LAB point, with a latency, a jitter, pixel noise and
// dropped frames. Pure and time-stepped like the rest of sim/: the closed loop's tracked run
// (sim/loop/tracked_loop.hpp) hands the observations to gazed at their arrival times.

#include "gazed/kinematics/camera.hpp"
#include "gazed/kinematics/head.hpp"
#include "gazed/sim/rng.hpp"
#include "gazed/sim/scenario.hpp"

#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

namespace gazed::sim {

/// A pendulum hanging over the TR394 7 target, swinging in the LAB y-z plane (across the line
/// of sight from the head, ~84 cm away): its bob's arc, y = L sin(theta), z rises by
/// L (1 - cos(theta)), theta = theta0 sin(2 pi t / T), L = g T^2 / (4 pi^2).
struct Pendulum {
  kin::Vec3 centre = kCircleTarget;  ///< the bob at rest, mm
  double amplitude_mm = 150;         ///< horizontal swing, each way
  double period_s = 4;
  TargetState at(double t_s) const;
};

/// A random smooth path around the TR394 7 target: per LAB axis a sum of three sinusoids of
/// random frequencies (0.05 .. 0.35 Hz), amplitudes and phases drawn from the seed.
class Wander {
 public:
  explicit Wander(std::uint64_t seed, kin::Vec3 centre = kCircleTarget);
  TargetState at(double t_s) const;

 private:
  kin::Vec3 centre_;
  struct Wave {
    double amplitude_mm, omega, phase;
  };
  std::array<std::array<Wave, 3>, 3> waves_{};  // per axis
};

/// The names of the scenarios with a tracked target: TR394 7's circle for the arm and the
/// target on a pendulum or a wandering path ("circle-pendulum", "circle-wander").
std::unique_ptr<Scenario> make_tracked_scenario(std::string_view name, std::uint64_t seed);
std::vector<std::string> tracked_scenario_names();

/// What the tracker sees and how it reports it.
struct TrackerFeedConfig {
  bool pixels = true;           ///< pixels in both cameras; false: LAB points
  double rate_hz = 30;          ///< frames a second (before drops)
  double latency_s = 0.060;     ///< image to arrival at gazed, mean
  double jitter_s = 0.010;      ///< arrival uniform in latency ± jitter (order kept)
  double pixel_noise_px = 0.5;  ///< Gaussian, per pixel coordinate (sigma)
  double lab_noise_mm = 0.5;    ///< Gaussian, per LAB coordinate (sigma), LAB points
  double drop_prob = 0.05;      ///< frames lost
  double start_s = 0.5;         ///< first frame
  double stop_s = 1e300;        ///< no frame from here on (the stream stops)
  std::uint64_t seed = 1;
};

/// One observation as sent: when its image was taken and when it arrives.
struct TrackerObservation {
  double t_image_s = 0;
  double t_arrival_s = 0;
  std::optional<kin::Vec3> lab_mm;
  std::optional<std::array<kin::Vec2, 2>> pixels;  ///< left, right
};

/// Frames at rate_hz; each is taken when the world is at its time (take_frame), queued, and
/// handed out at its arrival (take_arrived).
class TrackerFeed {
 public:
  TrackerFeed(const TrackerFeedConfig& config, const kin::HeadModel& true_head);

  /// The next moment something happens: a frame to take or an observation arriving.
  double next_event_s() const;
  /// The world at t_s = next_frame_s(): the true pose, motor angles and target.
  double next_frame_s() const { return next_frame_s_; }
  void take_frame(double t_s, const kin::Loc& true_loc, const kin::HeadAngles& true_angles,
                  const kin::Vec3& true_target);
  /// The observations arrived by t_s, in order.
  std::vector<TrackerObservation> take_arrived(double t_s);

  std::uint64_t frames() const { return frames_; }
  std::uint64_t dropped() const { return dropped_; }
  std::uint64_t out_of_view() const { return out_of_view_; }

 private:
  TrackerFeedConfig config_;
  const kin::HeadModel& head_;
  Rng rng_;
  double next_frame_s_;
  std::uint64_t index_ = 0;
  double last_arrival_s_ = 0;
  std::deque<TrackerObservation> queue_;
  std::uint64_t frames_ = 0, dropped_ = 0, out_of_view_ = 0;
};

}  // namespace gazed::sim
