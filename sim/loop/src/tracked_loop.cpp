#include "gazed/sim/tracked_loop.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace gazed::sim {

namespace {

engine::Observe to_command(const TrackerObservation& o) {
  engine::Observe c;
  // The wire's whole microseconds (the control socket's t_us).
  c.t_us = std::round(o.t_image_s * 1e6);
  c.lab_mm = o.lab_mm;
  c.pixels = o.pixels;
  return c;
}

/// The true motor angles (the controller's) as head angles (no calibration offsets: the
/// simulated head's motor zero is its kinematic zero).
kin::HeadAngles true_angles(const DeviceWorld& w) {
  const MotorController& c = w.controller();
  return {kin::deg_to_rad(c.angle_deg(drivers::Axis::tilt)),
          kin::deg_to_rad(c.angle_deg(drivers::Axis::left)),
          kin::deg_to_rad(c.angle_deg(drivers::Axis::right))};
}

struct HeldSample {
  double t_s;
  kin::Loc loc;
  kin::HeadAngles angles;
};

}  // namespace

TrackedRunResult run_tracked(const TrackedRunOptions& options) {
  LoopOptions o = options.loop;
  o.keep_motor_tx = false;
  o.world.keep_command_log = true;
  ClosedLoop loop(o);
  const kin::HeadModel truth_head(o.world.geometry);
  TrackerFeed feed(options.feed, truth_head);
  TrackedRunResult r;
  const double t_end = options.duration_s;
  const config::Config& cfg = o.config;
  const double rest_s = options.feed.stop_s + (cfg.tracker.coast_ms + cfg.tracker.stop_ms) / 1000.0 + 1.0;
  std::vector<HeldSample> held;
  double next_held_s = rest_s;
  while (loop.now() < t_end) {
    const double t = std::min({feed.next_event_s(), t_end, next_held_s});
    loop.run_until(t);
    const double now = loop.now();
    if (now >= next_held_s && now < t_end) {
      held.push_back({now, loop.world().true_loc(now), true_angles(loop.world())});
      next_held_s += 0.01;
    }
    if (feed.next_frame_s() <= now && now < options.feed.stop_s)
      feed.take_frame(now, loop.world().true_loc(now), true_angles(loop.world()),
                      loop.world().target(now));
    bool sent = false;
    for (const TrackerObservation& obs : feed.take_arrived(now)) {
      loop.engine().command(engine::Command{to_command(obs)}, now);
      ++r.sent;
      sent = true;
    }
    if (sent) loop.flush(now);
  }
  r.world = loop.world().summary();
  for (std::size_t side = 0; side < 2; ++side) r.camera[side] = loop.world().camera_summary(side);
  r.host = loop.host();
  r.controller = loop.world().controller().counters();
  r.final_phase = loop.engine().phase();
  r.truth_from_s = loop.world().truth_from_s();
  r.frames = feed.frames();
  r.dropped = feed.dropped();
  const engine::Status st = loop.engine().status(loop.now());
  if (st.tracker) r.tracker = *st.tracker;
  r.stale_at_end = r.tracker.target_stale;
  // What reached the motors, against the limits.
  const config::MotorLimits& lim = cfg.motors.limits;
  std::array<double, 3> last_t{-1, -1, -1};
  for (const CommandChange& c : loop.world().command_log()) {
    const double a = std::abs(c.to_dps);
    r.max_command_dps[c.axis] = std::max(r.max_command_dps[c.axis], a);
    bool beyond = a > lim.velocity_dps + 1e-9;
    if (last_t[c.axis] >= 0 && c.to_dps != 0)  // a stop (S, FAULT) may be abrupt
      beyond |= std::abs(c.to_dps - c.from_dps) >
                lim.acceleration_dps2 * (c.t_s - last_t[c.axis]) + 0.001 + 1e-9;
    r.beyond_limits += beyond ? 1 : 0;
    last_t[c.axis] = c.t_s;
  }
  // The head on the held estimate.
  r.held_target_mm = loop.engine().stabilizer().target_at(loop.now());
  r.held_target_speed_mm_s = loop.engine().stabilizer().target_velocity_at(loop.now()).norm();
  double sum_sq = 0;
  std::size_t n = 0;
  for (const HeldSample& h : held)
    for (kin::Side side : {kin::Side::left, kin::Side::right}) {
      const double e = kin::rad_to_deg(
          truth_head.optic_axis_error(h.loc, h.angles, side, r.held_target_mm));
      sum_sq += e * e;
      r.held_max_deg = std::max(r.held_max_deg, e);
      ++n;
    }
  r.held_rms_deg = n ? std::sqrt(sum_sq / static_cast<double>(n)) : 0.0;
  return r;
}

}  // namespace gazed::sim
