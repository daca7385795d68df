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

/// Observations gazed must refuse, made from a good one (TrackedRunOptions::with_refusals).
std::vector<engine::Observe> refusals(const engine::Observe& good, double now_s) {
  std::vector<engine::Observe> out(good.pixels ? 6 : 5, good);
  out[0].t_us = std::nan("");
  out[1].t_us = std::round((now_s + 1.0) * 1e6);   // from the future
  out[2].t_us = std::round((now_s - 10.0) * 1e6);  // older than the history
  // out[3]: the same image again (out of order)
  out[4].t_us = good.t_us + 500;  // 0.5 ms later: too fast
  if (good.pixels) {
    out[5].t_us = good.t_us + 2000;  // in time, but
    (*out[5].pixels)[0].y() += 40;   // rows 40 px apart: rays centimetres apart
  }
  return out;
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
  o.world.truth_from_s = std::max(o.world.truth_from_s, options.feed.start_s + options.settle_s);
  ClosedLoop loop(o);
  if (options.sink) loop.set_truth_sink(options.sink);
  const kin::HeadModel truth_head(o.world.geometry);
  TrackerFeed feed(options.feed, truth_head);
  TrackedRunResult r;
  const double t_end = options.duration_s;
  const config::Config& cfg = o.config;
  const double rest_s =
      options.feed.stop_s + (cfg.tracker.coast_ms + cfg.tracker.stop_ms) / 1000.0 + 1.0;
  std::vector<HeldSample> held;
  double next_held_s = rest_s;
  double place_sq = 0, gap_sq = 0, estimate_sq = 0, velocity_sq = 0, lateral_sq = 0,
         next_estimate_s = 0;
  std::uint64_t estimated = 0;
  std::uint64_t placed = 0;
  while (loop.now() < t_end) {
    const double t = std::min({feed.next_event_s(), t_end, next_held_s, next_estimate_s});
    loop.run_until(t);
    const double now = loop.now();
    if (now >= next_estimate_s) {
      if (now >= loop.world().truth_from_s()) {
        const double d =
            (loop.engine().stabilizer().target_at(now) - loop.world().target(now)).norm();
        estimate_sq += d * d;
        const kin::Vec3 e3 = loop.engine().stabilizer().target_at(now) - loop.world().target(now);
        lateral_sq += e3.y() * e3.y() + e3.z() * e3.z();
        const double dv = (loop.engine().stabilizer().target_velocity_at(now) -
                           loop.world().scenario().target(now).velocity_lab)
                              .norm();
        velocity_sq += dv * dv;
        ++estimated;
      }
      next_estimate_s += 0.01;
    }
    if (now >= next_held_s && now < t_end) {
      held.push_back({now, loop.world().true_loc(now), true_angles(loop.world())});
      next_held_s += 0.01;
    }
    if (feed.next_frame_s() <= now && now < options.feed.stop_s)
      feed.take_frame(now, loop.world().true_loc(now), true_angles(loop.world()),
                      loop.world().target(now));
    bool sent = false;
    for (const TrackerObservation& obs : feed.take_arrived(now)) {
      const engine::Reply reply = loop.engine().command(engine::Command{to_command(obs)}, now);
      ++r.sent;
      sent = true;
      if (options.with_refusals)
        for (const engine::Observe& bad : refusals(to_command(obs), now)) {
          loop.engine().command(engine::Command{bad}, now);
          ++r.sent;
        }
      if (!reply.ok || !reply.observation || !reply.observation->point_lab_mm) continue;
      const double d = (*reply.observation->point_lab_mm -
                        loop.world().scenario().target(obs.t_image_s).position_lab)
                           .norm();
      place_sq += d * d;
      r.placement_max_mm = std::max(r.placement_max_mm, d);
      const double gap = reply.observation->gap_mm.value_or(0.0);
      gap_sq += gap * gap;
      ++placed;
    }
    if (sent) loop.flush(now);
  }
  if (placed > 0) {
    r.placement_rms_mm = std::sqrt(place_sq / static_cast<double>(placed));
    r.gap_rms_mm = std::sqrt(gap_sq / static_cast<double>(placed));
  }
  if (estimated > 0) {
    r.estimate_rms_mm = std::sqrt(estimate_sq / static_cast<double>(estimated));
    r.estimate_lateral_rms_mm = std::sqrt(lateral_sq / static_cast<double>(estimated));
    r.estimate_velocity_rms_mm_s = std::sqrt(velocity_sq / static_cast<double>(estimated));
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
  r.truth_from_s = loop.world().truth_from_s();
  const config::MotorLimits& lim = cfg.motors.limits;
  std::array<double, 3> last_t{-1, -1, -1};
  for (const CommandChange& c : loop.world().command_log()) {
    const double a = std::abs(c.to_dps);
    r.max_command_dps[c.axis] = std::max(r.max_command_dps[c.axis], a);
    bool beyond = a > lim.velocity_dps + 1e-9;
    if (last_t[c.axis] >= 0 && c.to_dps != 0)  // a stop (S, FAULT) may be abrupt
      beyond |= std::abs(c.to_dps - c.from_dps) >
                lim.acceleration_dps2 * (c.t_s - last_t[c.axis]) + 0.001 + 1e-9;
    // Counted in the truth window: before it the aim slews (Supervisor::begin_aim) at the
    // controller's own speed, as at every start.
    if (beyond && c.t_s >= r.truth_from_s && r.beyond_limits++ == 0) r.first_beyond_s = c.t_s;
    last_t[c.axis] = c.t_s;
  }
  // The head on the held estimate.
  r.held_target_mm = loop.engine().stabilizer().target_at(loop.now());
  r.held_target_speed_mm_s = loop.engine().stabilizer().target_velocity_at(loop.now()).norm();
  double sum_sq = 0;
  std::size_t n = 0;
  for (const HeldSample& h : held)
    for (kin::Side side : {kin::Side::left, kin::Side::right}) {
      const double e =
          kin::rad_to_deg(truth_head.optic_axis_error(h.loc, h.angles, side, r.held_target_mm));
      sum_sq += e * e;
      r.held_max_deg = std::max(r.held_max_deg, e);
      ++n;
    }
  r.held_rms_deg = n ? std::sqrt(sum_sq / static_cast<double>(n)) : 0.0;
  return r;
}

}  // namespace gazed::sim
