#include "gazed/sim/simulation.hpp"

#include "gazed/control/gaze_rate.hpp"
#include "gazed/sim/rng.hpp"
#include "gazed/sim/truth.hpp"
#include "gazed/sim/wire_format.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

namespace gazed::sim {

namespace {

using drivers::Axis;
using drivers::MotorCommand;
using drivers::MotorReply;
constexpr double kNever = std::numeric_limits<double>::infinity();

double line_time(std::size_t bytes, double baud, double bits) {
  return static_cast<double>(bytes) * bits / baud;
}

/// The host's side of the motor line: a queue of commands not yet written, one command on the
/// wire at a time, and the written commands still waiting for their replies (in order).
class HostMotorLine {
 public:
  HostMotorLine(double baud, double bits, bool flow_control, int buffer)
      : baud_(baud), bits_(bits), flow_control_(flow_control), buffer_(buffer) {}

  /// Queues a command; a velocity replaces an unsent velocity of the same axis.
  bool enqueue(const MotorCommand& c) {
    const double wire = line_time(command_bytes(c), baud_, bits_);
    if (c.kind == MotorCommand::Kind::velocity) {
      for (Pending& p : pending_) {
        if (p.command.kind == MotorCommand::Kind::velocity && p.command.axis == c.axis) {
          p = Pending{c, wire};
          return true;  // replaced
        }
      }
    }
    pending_.push_back(Pending{c, wire});
    return false;
  }
  void enqueue_front(const MotorCommand& c) {
    pending_.push_front(Pending{c, line_time(command_bytes(c), baud_, bits_)});
  }
  void drop_velocities() {
    std::erase_if(pending_, [](const Pending& p) { return p.command.kind == MotorCommand::Kind::velocity; });
  }

  /// Starts writing the next command if the line is free and the buffer allows it.
  void try_start(double t) {
    if (on_wire_ || pending_.empty()) return;
    if (flow_control_ && static_cast<int>(unanswered_.size()) >= buffer_) return;
    const Pending p = pending_.front();
    const MotorCommand c = p.command;
    pending_.pop_front();
    wire_command_ = c;
    wire_end_ = t + p.wire_s;
    on_wire_ = true;
    unanswered_.push_back(c);
    ++sent_;
    max_unanswered_ = std::max(max_unanswered_, static_cast<int>(unanswered_.size()));
  }
  double next_arrival() const { return on_wire_ ? wire_end_ : kNever; }
  /// The command on the wire has arrived at the controller.
  MotorCommand complete() {
    on_wire_ = false;
    return wire_command_;
  }
  /// A reply came: it answers the oldest unanswered command.
  std::optional<MotorCommand> answered() {
    if (unanswered_.empty()) return std::nullopt;
    const MotorCommand c = unanswered_.front();
    unanswered_.pop_front();
    return c;
  }
  /// How long the line is still busy with what is written or queued, s.
  double backlog(double t) const {
    double b = on_wire_ ? std::max(0.0, wire_end_ - t) : 0.0;
    for (const Pending& p : pending_) b += p.wire_s;
    return b;
  }
  std::uint64_t sent() const { return sent_; }
  int max_unanswered() const { return max_unanswered_; }

 private:
  double baud_, bits_;
  bool flow_control_;
  int buffer_;
  struct Pending {
    MotorCommand command;
    double wire_s;  // its time on the wire
  };
  std::deque<Pending> pending_;
  std::deque<MotorCommand> unanswered_;
  bool on_wire_ = false;
  MotorCommand wire_command_{};
  double wire_end_ = 0;
  std::uint64_t sent_ = 0;
  int max_unanswered_ = 0;
};

/// The controller-to-host direction: replies written one after another.
class ReplyLine {
 public:
  ReplyLine(double baud, double bits) : baud_(baud), bits_(bits) {}
  struct InFlight {
    double t_end;
    double wire_s;
    MotorReply reply;
  };
  void write(const TimedReply& r) {
    const double wire = line_time(reply_bytes(r.reply), baud_, bits_);
    const double start = std::max(r.t_s, free_at_);
    free_at_ = start + wire;
    queue_.push_back({free_at_, wire, r.reply});
  }
  double next_arrival() const { return queue_.empty() ? kNever : queue_.front().t_end; }
  InFlight pop() {
    const InFlight f = queue_.front();
    queue_.pop_front();
    return f;
  }

 private:
  double baud_, bits_;
  double free_at_ = 0;
  std::deque<InFlight> queue_;
};

struct PendingStep {
  double t_s;
  control::PoseSample sample;
};

/// Streaming statistics of the error of one camera (or both), with the samples kept for p95.
class SimErrorAccumulator {
 public:
  void reserve(std::size_t n) { values_.reserve(n); }
  void add(double deg, double mm) {
    values_.push_back(static_cast<float>(deg));
    sum_ += deg;
    sum2_ += deg * deg;
    max_ = std::max(max_, deg);
    sum2_mm_ += mm * mm;
    max_mm_ = std::max(max_mm_, mm);
  }
  SimErrorStats stats() {
    SimErrorStats s;
    const double n = static_cast<double>(values_.size());
    if (values_.empty()) return s;
    s.mean_deg = sum_ / n;
    s.rms_deg = std::sqrt(sum2_ / n);
    s.max_deg = max_;
    s.rms_mm = std::sqrt(sum2_mm_ / n);
    s.max_mm = max_mm_;
    const auto k = static_cast<std::size_t>(std::ceil(0.95 * n)) - 1;
    std::nth_element(values_.begin(), values_.begin() + static_cast<std::ptrdiff_t>(k), values_.end());
    s.p95_deg = values_[k];
    return s;
  }

 private:
  std::vector<float> values_;
  double sum_ = 0, sum2_ = 0, max_ = 0, sum2_mm_ = 0, max_mm_ = 0;
};

control::Axis control_axis(Axis a) { return static_cast<control::Axis>(drivers::axis_index(a)); }

}  // namespace

std::string check(const SimConfig& c) {
  if (!make_scenario(c.scenario, c.seed)) {
    std::string known;
    for (const std::string& n : scenario_names()) known += (known.empty() ? "" : ", ") + n;
    return "unknown scenario '" + c.scenario + "' (" + known + ")";
  }
  if (!(std::isfinite(c.duration_s) && c.duration_s > 0 && c.duration_s <= 7 * 24 * 3600.0))
    return "duration_s must be positive (at most a week)";
  if (!(c.val.baud > 0 && c.motor_baud > 0)) return "baud rates must be positive";
  if (!(c.val.bits_per_byte > 0 && c.motor_bits_per_byte > 0)) return "bits per byte must be positive";
  if (!(c.stamp_jitter_s >= 0 && c.processing_s >= 0)) return "jitter and processing must be >= 0";
  if (!(c.val.noise_mm >= 0 && c.val.noise_deg >= 0)) return "noise must be >= 0";
  // "C" + 6 x (" " + 14 columns) is 91 bytes; 15 columns would pass PROTOCOLS.md's 96.
  if (c.val.field_width < 0 || c.val.field_width > 14)
    return "val field width must be 0 .. 14 (wider lines exceed PROTOCOLS.md's 96 bytes), got " +
           std::to_string(c.val.field_width);
  if (!(c.motor.lag_s >= 0 && c.motor.period_s > 0 && c.motor.buffer_size > 0))
    return "motor lag must be >= 0, period and buffer positive";
  if (c.readback_every < 0) return "readback_every must be >= 0";
  if (!(c.truth_period_s > 0)) return "truth_period_s must be positive";
  if (!(c.val.protocol == ValProtocol::robotalk || c.val.probocom_cycle_s >= 0))
    return "probocom_cycle_s must be >= 0";
  control::StabilizerConfig sc = c.stabilizer;
  sc.method = c.method;
  const control::ConfigError e = control::check_config(sc);
  if (!e.ok()) return std::string("stabilizer.") + e.field + ": " + e.problem;
  return {};
}

SimResult run_simulation(const SimConfig& cfg, const SimTruthSink& sink) {
  SimResult out;
  const std::unique_ptr<Scenario> scenario = make_scenario(cfg.scenario, cfg.seed);
  const kin::HeadModel head(cfg.geometry);
  control::StabilizerConfig stab_cfg = cfg.stabilizer;
  stab_cfg.method = cfg.method;
  control::Stabilizer stab(head, stab_cfg);
  const TruthEvaluator truth(head);
  Rng jitter_rng = Rng::derived(cfg.seed, 5);

  // The cameras start on the target, as TR394 6.2's program points them before its loop.
  MotorControllerConfig motor_cfg = cfg.motor;
  if (cfg.random_motor_phase) motor_cfg.phase_s = Rng::derived(cfg.seed, 7).uniform(0.0, motor_cfg.period_s);
  std::array<double, 3> initial_deg{};
  {
    const ArmPose p0 = scenario->arm(0.0);
    const kin::AimResult a0 =
        head.aim(control::loc_from_pose(p0.position_lab, p0.lab_from_tool), scenario->target(0.0).position_lab);
    if (a0.ok())
      initial_deg = {kin::rad_to_deg(a0.angles.tilt), kin::rad_to_deg(a0.angles.pan_left),
                     kin::rad_to_deg(a0.angles.pan_right)};
  }
  MotorController motors(motor_cfg, initial_deg, 0.0);
  ValSensor val(cfg.val, *scenario, cfg.seed, 0.0);
  HostMotorLine line(cfg.motor_baud, cfg.motor_bits_per_byte, cfg.flow_control, motor_cfg.buffer_size);
  ReplyLine reply_line(cfg.motor_baud, cfg.motor_bits_per_byte);
  std::vector<TimedReply> produced;
  produced.reserve(16);

  const std::vector<TargetEvent> target_events = scenario->target_events(cfg.duration_s);
  std::size_t next_target_event = 0, next_switch = 0;
  std::deque<PendingStep> steps;

  // probocom: the host's outstanding request and the reply it will get.
  const bool probocom = cfg.val.protocol == ValProtocol::probocom;
  double request_sent_s = 0;
  ValFrame probocom_reply;
  const double request_wire_s = val.wire_time_s(2);  // "L\r"
  if (probocom) probocom_reply = val.answer(request_sent_s + request_wire_s);

  // Start-up: the host reads every axis's angle once.
  for (Axis a : drivers::kAxes) line.enqueue(MotorCommand{MotorCommand::Kind::position, a, 0.0});
  line.try_start(0.0);

  bool stop_pending = false;
  std::uint64_t step_count = 0;
  std::size_t readback_axis = 0;
  std::array<double, 3> last_sent_dps{};
  control::Status last_status = control::Status::no_data;
  double first_sample_t = -1, last_sample_t = 0;

  const auto truth_ticks = static_cast<std::uint64_t>(std::floor(cfg.duration_s / cfg.truth_period_s + 1e-9));
  std::uint64_t tick = 0;
  const std::uint64_t tenth = std::max<std::uint64_t>(1, (truth_ticks + 1) / 10);
  SimErrorAccumulator acc_all, acc_cam[2];
  std::array<double, 3> truth_aim_deg{};
  acc_all.reserve(2 * (truth_ticks + 1));
  acc_cam[0].reserve(truth_ticks + 1);
  acc_cam[1].reserve(truth_ticks + 1);
  std::array<double, 2> first_sum{}, last_sum{};
  std::array<double, 3> first_axis{}, last_axis{};
  std::uint64_t first_n = 0, last_n = 0;

  auto advance_motors = [&](double t) {
    produced.clear();
    motors.advance(t, produced);
    for (const TimedReply& r : produced) reply_line.write(r);
  };
  auto send_axis = [&](Axis a, double dps) {
    ++out.velocity_commands;
    if (line.enqueue(MotorCommand{MotorCommand::Kind::velocity, a, dps})) ++out.replaced_commands;
  };

  for (;;) {
    const double t_truth = static_cast<double>(tick) * cfg.truth_period_s;
    const double t_val = probocom ? probocom_reply.t_end_s : val.next_frame().t_end_s;
    const double t_step = steps.empty() ? kNever : steps.front().t_s;
    const double t_target =
        next_target_event < target_events.size() ? target_events[next_target_event].t_s : kNever;
    const std::array<double, 7> times{motors.next_event_s(), line.next_arrival(), reply_line.next_arrival(),
                                      t_val, t_step, t_target, tick <= truth_ticks ? t_truth : kNever};
    const auto which = static_cast<std::size_t>(std::min_element(times.begin(), times.end()) - times.begin());
    const double t = times[which];
    if (!(t <= cfg.duration_s)) break;
    advance_motors(t);
    switch (which) {
      case 0:  // a controller tick: done by advance_motors
        break;
      case 1: {  // a command's last byte reaches the controller
        const MotorCommand c = line.complete();
        produced.clear();
        motors.receive(c, t, produced);
        for (const TimedReply& r : produced) reply_line.write(r);
        line.try_start(t);
        break;
      }
      case 2: {  // a reply reaches the host
        const ReplyLine::InFlight f = reply_line.pop();
        const std::optional<MotorCommand> answered = line.answered();
        switch (f.reply.kind) {
          case MotorReply::Kind::position:
            ++out.readbacks;
            // Measured when the controller executed P: the reply's arrival minus its wire time.
            stab.observe_motor_angle(control_axis(f.reply.axis), kin::deg_to_rad(f.reply.value), t - f.wire_s);
            break;
          case MotorReply::Kind::error_fault:
            ++out.fault_errors;
            if (!stop_pending) {
              stop_pending = true;
              line.drop_velocities();
              line.enqueue_front(MotorCommand{MotorCommand::Kind::stop, Axis::tilt, 0.0});
            }
            break;
          case MotorReply::Kind::error_range: ++out.range_errors; break;
          case MotorReply::Kind::ack:
            if (answered && answered->kind == MotorCommand::Kind::velocity) {
              // The reply is written as the command executes: the model learns when it did.
              stab.on_command_executed(control_axis(answered->axis), kin::deg_to_rad(answered->value), t - f.wire_s);
            }
            if (answered && answered->kind == MotorCommand::Kind::stop) {
              stop_pending = false;
              stab.on_motors_stopped(t - f.wire_s);
              last_sent_dps = {};
            }
            break;
          default: break;
        }
        line.try_start(t);
        break;
      }
      case 3: {  // a VAL frame's terminator reaches the host
        const double stamp = t + (cfg.stamp_jitter_s > 0 ? jitter_rng.uniform(0.0, cfg.stamp_jitter_s) : 0.0);
        control::PoseSample s;
        bool accepted = true;  // false: the host's decoder drops the line (PROTOCOLS.md ranges)
        if (probocom) {
          // PROTOCOLS.md: stamp at the reply's arrival minus half the round trip.
          s.t_s = stamp - 0.5 * (stamp - request_sent_s);
          s.age_s = 0.0;
          s.loc = kin::Loc::from_val(probocom_reply.values);
          accepted = probocom_reply.accepted;
          // The host polls again once it has handled this reply.
          request_sent_s = stamp + cfg.processing_s;
          probocom_reply = val.answer(request_sent_s + request_wire_s);
        } else {
          const ValFrame& f = val.next_frame();
          s.t_s = stamp;
          s.age_s = val.wire_time_s(f.text.size());  // the host knows the frame's length
          s.loc = kin::Loc::from_val(f.values);
          accepted = f.accepted;
          val.pop_frame();
        }
        if (accepted)
          steps.push_back({stamp + cfg.processing_s, s});
        else
          ++out.rejected_frames;
        break;
      }
      case 4: {  // the host runs the stabilizer on a sample
        const PendingStep ps = steps.front();
        steps.pop_front();
        while (next_switch < cfg.switches.size() && cfg.switches[next_switch].t_s <= t) {
          stab.set_method(cfg.switches[next_switch].method);
          ++next_switch;
        }
        const control::StepResult& r = stab.step(ps.sample, t, line.backlog(t));
        ++out.samples;
        if (first_sample_t < 0) first_sample_t = ps.sample.t_s;
        last_sample_t = ps.sample.t_s;
        ++out.status_counts[static_cast<std::size_t>(r.status)];
        last_status = r.status;
        for (Axis a : drivers::kAxes) {
          const control::AxisCommand& c = r.axes[drivers::axis_index(a)];
          if (!c.send) continue;
          if (stop_pending) {
            ++out.dropped_commands;
            continue;
          }
          send_axis(a, c.velocity_dps);
          last_sent_dps[drivers::axis_index(a)] = c.velocity_dps;
          out.max_abs_command_dps[drivers::axis_index(a)] =
              std::max(out.max_abs_command_dps[drivers::axis_index(a)], std::fabs(c.velocity_dps));
        }
        ++step_count;
        if (cfg.readback_every > 0 && step_count % static_cast<std::uint64_t>(cfg.readback_every) == 0) {
          line.enqueue(MotorCommand{MotorCommand::Kind::position, drivers::kAxes[readback_axis], 0.0});
          readback_axis = (readback_axis + 1) % 3;
        }
        line.try_start(t);
        break;
      }
      case 5: {  // the operator gives the target
        const TargetEvent& e = target_events[next_target_event++];
        stab.set_target(e.target.position_lab, e.target.velocity_lab, e.t_s);
        break;
      }
      default: {  // ground truth
        const ArmPose pose = scenario->arm(t);
        const kin::Vec3 target = scenario->target(t).position_lab;
        const kin::HeadAngles m{kin::deg_to_rad(motors.angle_deg(Axis::tilt)),
                                kin::deg_to_rad(motors.angle_deg(Axis::left)),
                                kin::deg_to_rad(motors.angle_deg(Axis::right))};
        const GazeErrors g = truth.evaluate(pose, m, target);
        for (std::size_t side = 0; side < 2; ++side) {
          const double deg = kin::rad_to_deg(g.angle_rad[side]);
          acc_all.add(deg, g.distance_mm[side]);
          acc_cam[side].add(deg, g.distance_mm[side]);
          if (tick < tenth) first_sum[side] += deg;
          if (tick + tenth > truth_ticks) last_sum[side] += deg;
        }
        if (tick < tenth) ++first_n;
        if (tick + tenth > truth_ticks) ++last_n;
        const bool first = tick < tenth, last = tick + tenth > truth_ticks;
        if (first || last || sink) {
          const kin::AimResult aim =
              head.aim(control::loc_from_pose(pose.position_lab, pose.lab_from_tool), target);
          const control::AxisArray aim_rad = control::to_array(aim.angles);
          for (Axis a : drivers::kAxes) {
            const std::size_t i = drivers::axis_index(a);
            const double d = kin::rad_to_deg(aim_rad[i]) - motors.angle_deg(a);
            if (first) first_axis[i] += d;
            if (last) last_axis[i] += d;
            truth_aim_deg[i] = kin::rad_to_deg(aim_rad[i]);
          }
        }
        for (Axis a : drivers::kAxes) {
          const std::size_t i = drivers::axis_index(a);
          const double angle = motors.angle_deg(a);
          out.max_abs_angle_deg[i] = std::max(out.max_abs_angle_deg[i], std::fabs(angle));
          out.min_angle_deg[i] = tick == 0 ? angle : std::min(out.min_angle_deg[i], angle);
          out.max_angle_deg[i] = tick == 0 ? angle : std::max(out.max_angle_deg[i], angle);
        }
        if (sink) {
          SimTruthRecord rec;
          rec.t_s = t;
          for (std::size_t side = 0; side < 2; ++side) {
            rec.error_deg[side] = kin::rad_to_deg(g.angle_rad[side]);
            rec.error_mm[side] = g.distance_mm[side];
          }
          for (Axis a : drivers::kAxes) {
            const std::size_t i = drivers::axis_index(a);
            rec.motor_deg[i] = motors.angle_deg(a);
            rec.aim_deg[i] = truth_aim_deg[i];
          }
          rec.command_dps = last_sent_dps;
          rec.status = last_status;
          sink(rec);
        }
        ++tick;
        break;
      }
    }
  }

  out.all = acc_all.stats();
  for (std::size_t side = 0; side < 2; ++side) {
    out.camera[side] = acc_cam[side].stats();
    out.camera_drift_deg[side] = (last_n ? last_sum[side] / static_cast<double>(last_n) : 0.0) -
                                 (first_n ? first_sum[side] / static_cast<double>(first_n) : 0.0);
  }
  out.drift_deg = 0.5 * (out.camera_drift_deg[0] + out.camera_drift_deg[1]);
  for (std::size_t i = 0; i < 3; ++i)
    out.axis_drift_deg[i] = (last_n ? last_axis[i] / static_cast<double>(last_n) : 0.0) -
                            (first_n ? first_axis[i] / static_cast<double>(first_n) : 0.0);
  out.commands_sent = line.sent();
  out.max_unanswered = line.max_unanswered();
  out.faults = motors.counters().overflows;
  out.limit_stops = motors.counters().limit_stops;
  out.mean_sample_interval_s =
      out.samples > 1 ? (last_sample_t - first_sample_t) / static_cast<double>(out.samples - 1) : 0.0;
  return out;
}

}  // namespace gazed::sim
