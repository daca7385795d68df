#include "gazed/sim/device_world.hpp"

#include "gazed/sim/arm_joints.hpp"
#include "gazed/sim/wire_format.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gazed::sim {

namespace {

constexpr double kNever = std::numeric_limits<double>::infinity();

/// A number in [0, 1) from (key, k): the offset of window k of a repeated fault.
double unit_hash(std::uint64_t key, long long k) {
  std::uint64_t z = key ^ (0x9e3779b97f4a7c15ULL * static_cast<std::uint64_t>(k + 1));
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
}

FaultWindows windows(double at_s, double ms, double every_s, double jitter_s, std::uint64_t seed,
                     std::uint64_t kind) {
  return FaultWindows{at_s, ms, every_s, jitter_s, seed * 0x2545f4914f6cdd1dULL + kind};
}

std::unique_ptr<Scenario> scenario_of(const DeviceWorldConfig& c) {
  if (c.val_playback) return make_playback_scenario(c.val_playback->poses, c.val_playback->target);
  // joint-circle moves the joints of the arm VAL is configured with (arm.*, head.tool).
  auto s = c.scenario == "joint-circle" && c.val.arm ? make_joint_circle(*c.val.arm)
                                                     : make_scenario(c.scenario, c.seed);
  return s ? std::move(s) : make_scenario("circle", c.seed);
}

}  // namespace

double FaultWindows::start(long long k) const {
  if (k <= 0 || every_s <= 0) return at_s;
  const double room = std::max(0.0, std::min(jitter_s, every_s - ms / 1000.0));
  return at_s + every_s * static_cast<double>(k) + room * unit_hash(key, k);
}

long long FaultWindows::window_at(double t_s) const {
  if (at_s < 0 || !(t_s >= at_s)) return -1;
  const long long k = every_s > 0 ? static_cast<long long>(std::floor((t_s - at_s) / every_s)) : 0;
  return t_s >= start(k) && t_s < end(k) ? k : -1;
}

DeviceWorld::DeviceWorld(const DeviceWorldConfig& config, double t0_s)
    : config_(config),
      scenario_(scenario_of(config)),
      head_(config.geometry),
      truth_(head_),
      sensor_(config.val, *scenario_, config.seed, t0_s),
      fault_rng_(Rng::derived(config.seed, 0x6661756c74ULL)),
      t_(t0_s) {
  for (std::size_t i = 0; i < (config.motor_per_axis ? 3u : 1u); ++i) {
    // One controller per axis: the same model, given only its own letter (another: E1).
    const auto axes =
        config.motor_per_axis ? drivers::AxisSet::only(drivers::kAxes[i]) : drivers::AxisSet::all();
    lines_.push_back(MotorLine{MotorController(config.motor, config.initial_motor_deg, t0_s),
                               drivers::MotorCommandDecoder(axes),
                               {},
                               t0_s,
                               t0_s,
                               {},
                               {},
                               false});
  }
  next_truth_s_ = t0_s;
  if (config_.faults.garbage_per_s > 0)
    next_garbage_s_ = t0_s - std::log(1.0 - fault_rng_.uniform()) / config_.faults.garbage_per_s;
  else
    next_garbage_s_ = kNever;
  const FaultConfig& f = config_.faults;
  stall_ = windows(f.stall_at_s, f.stall_ms, f.stall_every_s, f.jitter_s, config.seed, 1);
  silence_ = windows(f.motor_silent_at_s, f.motor_silent_ms, f.motor_silent_every_s, f.jitter_s,
                     config.seed, 2);
  flood_ = windows(f.flood_count > 0 ? f.flood_at_s : -1, 0, f.flood_every_s, f.jitter_s,
                   config.seed, 3);
  val_flood_ = windows(f.val_flood_ms > 0 && f.val_flood_hz > 0 ? f.val_flood_at_s : -1,
                       f.val_flood_ms, f.val_flood_every_s, f.jitter_s, config.seed, 4);
  val_close_ = windows(f.val_close_every_s > 0
                           ? (f.val_close_at_s >= 0 ? f.val_close_at_s : f.val_close_every_s)
                           : -1,
                       f.val_close_ms, f.val_close_every_s, f.jitter_s, config.seed, 5);
  motor_close_ = windows(f.motor_close_ms > 0 ? f.motor_close_at_s : -1, f.motor_close_ms, 0, 0,
                         config.seed, 6);
  if (val_flood_.at_s >= 0) next_val_flood_s_ = val_flood_.at_s;
  for (std::size_t i = 0; i < 3; ++i) seen_dps_[i] = commanded_dps(drivers::kAxes[i]);
}

kin::Loc DeviceWorld::true_loc(double t_s) const {
  const ArmPose p = scenario_->arm(t_s);
  kin::Transform lab_from_tool = kin::Transform::Identity();
  lab_from_tool.linear() = p.lab_from_tool;
  lab_from_tool.translation() = p.position_lab;
  return kin::loc_from_lab_from_tool(lab_from_tool);
}

bool DeviceWorld::motor_silent(double t_s) const { return silence_.window_at(t_s) >= 0; }

bool DeviceWorld::motor_closed(std::size_t line) const {
  return static_cast<int>(line) == config_.faults.motor_close_line &&
         motor_close_.window_at(t_) >= 0;
}

double DeviceWorld::next_motor_close_edge_s() const {
  if (motor_close_.at_s < 0) return kNever;
  if (t_ < motor_close_.at_s) return motor_close_.at_s;
  return t_ < motor_close_.end(0) ? motor_close_.end(0) : kNever;
}

std::pair<double, std::size_t> DeviceWorld::next_motor_byte() const {
  std::pair<double, std::size_t> next{kNever, 0};
  for (std::size_t i = 0; i < lines_.size(); ++i)
    if (!lines_[i].in.empty() && lines_[i].in.front().first < next.first)
      next = {lines_[i].in.front().first, i};
  return next;
}

std::pair<double, std::size_t> DeviceWorld::next_motor_tick() const {
  std::pair<double, std::size_t> next{kNever, 0};
  for (std::size_t i = 0; i < lines_.size(); ++i)
    if (const double t = lines_[i].controller.next_event_s(); t < next.first) next = {t, i};
  return next;
}

double DeviceWorld::val_next_close_s() const {
  const FaultConfig& f = config_.faults;
  if (f.val_close_every_s <= 0) return kNever;
  if (f.val_close_count > 0 && val_closes_done_ >= f.val_close_count) return kNever;
  return val_close_.start(val_closes_done_);
}

void DeviceWorld::host_to_val(double t_s, std::string_view bytes) {
  if (config_.val.protocol != ValProtocol::probocom || val_closed_ || config_.val_playback) return;
  const double byte_s = config_.val.bits_per_byte / config_.val.baud;
  double t = t_s;
  for (char c : bytes) {
    t += byte_s;
    if (auto q = request_decoder_.push(c)) {
      const bool joints = q->request == drivers::ProbocomRequest::joints;
      if (q->understood && (!joints || sensor_.knows_joints())) {
        probocom_answers_.push_back(sensor_.answer(t, joints));
      } else {
        // "?" for anything else, and for J from a VAL without the arm's DH table
        // (ValSensorConfig::arm) to give joint angles.
        ValFrame refusal;
        refusal.text = std::string(drivers::kProbocomRefusal);
        refusal.t_start_s = t;
        refusal.t_end_s = t + static_cast<double>(refusal.text.size()) * byte_s;
        probocom_answers_.push_back(refusal);
      }
    }
  }
}

void DeviceWorld::host_to_motor(std::size_t line, double t_s, std::string_view bytes) {
  if (line >= lines_.size()) return;
  if (motor_closed(line)) {  // unplugged: nothing reaches the controller
    stats_.motor_close_lost_bytes += bytes.size();
    return;
  }
  MotorLine& m = lines_[line];
  const double byte_s = config_.motor_bits_per_byte / config_.motor_baud;
  double t = std::max(t_s, m.in_free_s);
  for (char c : bytes) {
    t += byte_s;
    m.in.emplace_back(t, c);
  }
  m.in_free_s = t;
}

void DeviceWorld::flood_controller(double t_s, int n, std::size_t line) {
  advance(t_s);
  flood_now(lines_[std::min(line, lines_.size() - 1)], t_s, n);
  deliver_all_replies();
  observe_commands(t_s);
  count_faults();
}

void DeviceWorld::count_faults() {
  stats_.faults = 0;
  for (std::size_t i = 0; i < lines_.size(); ++i) {
    stats_.line_faults[i] = lines_[i].controller.counters().overflows;
    stats_.faults += stats_.line_faults[i];
  }
}

void DeviceWorld::flood_now(MotorLine& line, double t_s, int n) {
  MotorController& controller = line.controller;
  const std::uint64_t overflows = controller.counters().overflows;
  stats_.flooded_commands += static_cast<std::uint64_t>(std::max(n, 0));
  drivers::MotorCommand c;
  c.kind = drivers::MotorCommand::Kind::velocity;
  // The flooded controller's own axis (a per-axis one accepts no other).
  c.axis = lines_.size() == 1 ? drivers::Axis::tilt
                              : drivers::kAxes[static_cast<std::size_t>(&line - lines_.data())];
  c.value = 0;
  // The replies go to whoever flooded the line, not to the host.
  std::vector<TimedReply> theirs;
  for (int i = 0; i < n; ++i) controller.receive(c, t_s, theirs);
  stats_.flood_overflows += controller.counters().overflows - overflows;
  line.flood_in_queue = controller.queued() > 0;
}

void DeviceWorld::motor_byte_arrives(MotorLine& m, char byte, double t_s) {
  if (motor_silent(t_s)) {  // a controller that stopped listening loses what it is sent
    ++stats_.silent_lost_bytes;
    return;
  }
  const auto line = m.decoder.push(byte);
  if (!line) return;
  ++stats_.commands_received;
  if (!line->command) {
    ++stats_.syntax_errors;
    drivers::MotorReply e1;
    e1.kind = drivers::MotorReply::Kind::error_syntax;
    m.replies.push_back(TimedReply{t_s, e1});
    return;
  }
  const drivers::MotorCommand& c = *line->command;
  if (!std::isfinite(c.value)) ++stats_.non_finite_commands;
  if (c.kind == drivers::MotorCommand::Kind::velocity) {
    ++stats_.velocity_commands;
    double& most = stats_.max_abs_commanded_dps[drivers::axis_index(c.axis)];
    most = std::max(most, std::abs(c.value));
  }
  const std::uint64_t overflows = m.controller.counters().overflows;
  m.controller.receive(c, t_s, m.replies);
  // A host command meeting a buffer that a flood filled is the flood's overflow, not the host's
  // (the host cannot count commands it did not send).
  (m.flood_in_queue ? stats_.flood_overflows : stats_.host_overflows) +=
      m.controller.counters().overflows - overflows;
}

void DeviceWorld::deliver_replies(MotorLine& m) {
  const double byte_s = config_.motor_bits_per_byte / config_.motor_baud;
  const bool closed = motor_closed(static_cast<std::size_t>(&m - lines_.data()));
  for (const TimedReply& r : m.replies) {
    if (motor_silent(r.t_s) || closed) continue;
    const std::string text = format_reply(r.reply);
    const double start = std::max(r.t_s, m.out_free_s);
    const double end = start + static_cast<double>(text.size()) * byte_s;
    m.out_free_s = end;
    m.out.push_back(Delivery{end, text});
    if (r.reply.kind == drivers::MotorReply::Kind::error_range) ++stats_.range_errors;
  }
  m.replies.clear();
}

void DeviceWorld::deliver_all_replies() {
  for (MotorLine& m : lines_) deliver_replies(m);
}

void DeviceWorld::emit_val(const ValFrame& frame) {
  const FaultConfig& f = config_.faults;
  if (val_closed_) return;
  if (stall_.window_at(frame.t_start_s) >= 0) return;
  if (f.drop_frame_prob > 0 && fault_rng_.uniform() < f.drop_frame_prob) {
    ++stats_.dropped_frames;
    return;
  }
  std::string text = frame.text;
  bool flipped = false;
  if (f.truncate_frame_prob > 0 && text.size() > 4 &&
      fault_rng_.uniform() < f.truncate_frame_prob) {
    ++stats_.truncated_frames;
    text.resize(
        1 + static_cast<std::size_t>(fault_rng_.uniform() * static_cast<double>(text.size() - 3)));
  }
  if (f.bitflip_per_byte > 0)
    for (char& c : text)
      if (fault_rng_.uniform() < f.bitflip_per_byte) {
        ++stats_.injected_bitflips;
        flipped = true;
        c = static_cast<char>(static_cast<unsigned char>(c) ^
                              (1u << static_cast<unsigned>(fault_rng_.uniform() * 8)));
      }
  ++stats_.val_frames;
  if (flipped) ++stats_.corrupted_frames;
  stats_.val_bytes += text.size();
  val_out_.push_back(Delivery{frame.t_end_s, std::move(text)});
}

void DeviceWorld::emit_flood_frame(double t_s) {
  const FaultConfig& f = config_.faults;
  // Frame k of a window at its start + k / val_flood_hz (no accumulated rounding),
  // k < ms * hz / 1000; then the next window's (FaultConfig::val_flood_every_s), if any.
  if (val_flood_sent_ == 0) ++stats_.val_floods;
  ++val_flood_sent_;
  const double n = std::floor(f.val_flood_ms / 1000.0 * f.val_flood_hz + 1e-9);
  if (static_cast<double>(val_flood_sent_) < n) {
    next_val_flood_s_ =
        val_flood_.start(val_flood_window_) + static_cast<double>(val_flood_sent_) / f.val_flood_hz;
  } else {
    val_flood_sent_ = 0;
    next_val_flood_s_ = f.val_flood_every_s > 0 ? val_flood_.start(++val_flood_window_) : kNever;
  }
  if (val_closed_) return;
  std::string text =
      format_val_location(config_.val.protocol, true_loc(t_s).to_val(), config_.val.field_width);
  ++stats_.flood_frames;
  stats_.val_bytes += text.size();
  val_out_.push_back(Delivery{t_s, std::move(text)});
}

void DeviceWorld::observe_commands(double t_s) {
  const FaultConfig& f = config_.faults;
  bool all_zero = true;
  bool plugged_zero = true;  // every axis whose line is plugged at 0
  for (std::size_t i = 0; i < 3; ++i) {
    const double now = commanded_dps(drivers::kAxes[i]);
    all_zero &= now == 0.0;
    plugged_zero &= now == 0.0 || motor_closed(line_of(drivers::kAxes[i]));
    if (now == seen_dps_[i]) continue;
    ++stats_.command_changes;
    if (config_.keep_command_log) command_log_.push_back(CommandChange{t_s, i, seen_dps_[i], now});
    seen_dps_[i] = now;
    if (now == 0.0) continue;
    // The first change to a non-zero velocity after each disturbance: the host is back.
    if (stall_stopped_ && stats_.stall_resume_ms < 0 && t_s >= f.stall_at_s + f.stall_ms / 1000.0)
      stats_.stall_resume_ms = (t_s - (f.stall_at_s + f.stall_ms / 1000.0)) * 1000.0;
    const double silent_end_s = f.motor_silent_at_s + f.motor_silent_ms / 1000.0;
    if (f.motor_silent_at_s >= 0 && stats_.silent_resume_ms < 0 && t_s >= silent_end_s)
      stats_.silent_resume_ms = (t_s - silent_end_s) * 1000.0;
    if (!val_closed_ && !stats_.val_reopens.empty() &&
        stats_.val_reopens.back().resumed_after_ms < 0)
      stats_.val_reopens.back().resumed_after_ms = (t_s - stats_.val_reopens.back().t_s) * 1000.0;
    if (flood_stopped_ && stats_.flood_resume_ms < 0)
      stats_.flood_resume_ms = (t_s - f.flood_at_s) * 1000.0 - stats_.flood_stop_ms;
    if (stats_.motor_closures > 0 && !motor_was_closed_ && stats_.motor_close_resume_ms < 0)
      stats_.motor_close_resume_ms = (t_s - motor_close_.end(0)) * 1000.0;
  }
  if (floods_done_ > 0 && !flood_stopped_ && all_zero) {
    flood_stopped_ = true;
    stats_.flood_stop_ms = (t_s - f.flood_at_s) * 1000.0;
  }
  const bool closed = motor_close_.at_s >= 0 && motor_close_.window_at(t_s) >= 0;
  if (closed && !motor_was_closed_) ++stats_.motor_closures;
  motor_was_closed_ = closed;
  if (closed && plugged_zero && stats_.motor_close_stop_ms < 0)
    stats_.motor_close_stop_ms = (t_s - motor_close_.at_s) * 1000.0;
  if (f.stall_at_s >= 0 && f.stall_ms > 0 && !stall_stopped_ && t_s >= f.stall_at_s && all_zero) {
    stall_stopped_ = true;
    stats_.stall_stop_ms = (t_s - f.stall_at_s) * 1000.0;
  }
  if (val_closed_ && all_zero) val_all_zero_while_away_ = true;
  observe_windows(t_s, all_zero);
}

void DeviceWorld::observe_windows(double t_s, bool all_zero) {
  if (const long long k = stall_.window_at(t_s); k >= 0) {
    if (k != stall_window_) {
      stall_window_ = k;
      ++stats_.stalls;
      stats_.stall_stops_ms.push_back(-1);
    }
    if (all_zero && stats_.stall_stops_ms.back() < 0)
      stats_.stall_stops_ms.back() = (t_s - stall_.start(k)) * 1000.0;
  }
  if (const long long k = silence_.window_at(t_s); k >= 0 && k != silence_window_) {
    silence_window_ = k;
    ++stats_.motor_silences;
  }
}

void DeviceWorld::inject_garbage(double t_s) {
  if (!val_closed_) {
    const auto n = 1 + static_cast<std::size_t>(fault_rng_.uniform() * 40);
    std::string junk(n, '\0');
    for (char& c : junk) c = static_cast<char>(fault_rng_.next() & 0xff);
    stats_.injected_garbage_bytes += n;
    ++stats_.garbage_bursts;
    val_out_.push_back(Delivery{t_s, std::move(junk)});
  }
  next_garbage_s_ = t_s - std::log(1.0 - fault_rng_.uniform()) / config_.faults.garbage_per_s;
}

void DeviceWorld::truth_at(double t_s) {
  const ArmPose pose = scenario_->arm(t_s);
  const kin::HeadAngles motors{kin::deg_to_rad(motor_angle_deg(drivers::Axis::tilt)),
                               kin::deg_to_rad(motor_angle_deg(drivers::Axis::left)),
                               kin::deg_to_rad(motor_angle_deg(drivers::Axis::right))};
  const GazeErrors g = truth_.evaluate(pose, motors, scenario_->target(t_s).position_lab);
  const bool counted = t_s >= config_.truth_from_s && t_s < config_.truth_until_s;
  for (std::size_t side = 0; side < 2; ++side)
    last_error_deg_[side] = kin::rad_to_deg(g.angle_rad[side]);
  if (counted) {
    errors_.add(last_error_deg_, g.distance_mm);
    ++stats_.truth_samples;
  }
  for (std::size_t i = 0; i < 3; ++i) {
    stats_.max_abs_angle_deg[i] =
        std::max(stats_.max_abs_angle_deg[i], std::abs(motor_angle_deg(drivers::kAxes[i])));
    stats_.max_abs_velocity_dps[i] =
        std::max(stats_.max_abs_velocity_dps[i], std::abs(motor_velocity_dps(drivers::kAxes[i])));
  }
  if (truth_observer_) {
    TruthSample s;
    s.t_s = t_s;
    s.counted = counted;
    s.error_deg = last_error_deg_;
    s.error_mm = g.distance_mm;
    for (std::size_t i = 0; i < 3; ++i) s.motor_deg[i] = motor_angle_deg(drivers::kAxes[i]);
    truth_observer_(s);
  }
}

double DeviceWorld::next_val_s() const {
  // The next robotalk frame's end, or the next recorded chunk.
  if (const auto& p = config_.val_playback)
    return next_playback_ < p->chunks.size() ? p->chunks[next_playback_].t_s : kNever;
  return config_.val.protocol == ValProtocol::robotalk ? sensor_.next_frame().t_end_s : kNever;
}

double DeviceWorld::next_flood_s() const {
  if (flood_.at_s < 0 || (flood_.every_s <= 0 && floods_done_ > 0)) return kNever;
  return flood_.start(floods_done_);
}

double DeviceWorld::next_event_s() const { return std::min(next_output_s(), next_truth_s_); }

double DeviceWorld::next_output_s() const {
  double t = kNever;
  for (const Delivery& d : val_out_) t = std::min(t, d.t_s);
  for (const MotorLine& m : lines_)
    for (const Delivery& d : m.out) t = std::min(t, d.t_s);
  t = std::min(t, next_val_s());
  if (!probocom_answers_.empty()) t = std::min(t, probocom_answers_.front().t_end_s);
  t = std::min({t, next_motor_byte().first, next_motor_tick().first, next_motor_close_edge_s()});
  t = std::min(t, next_garbage_s_);
  t = std::min(t, val_closed_ ? val_close_until_s_ : val_next_close_s());
  t = std::min(t, next_flood_s());
  t = std::min(t, next_val_flood_s_);
  return t;
}

void DeviceWorld::advance(double t_s) {
  // Events in time order up to t_s; each kind is handled at its own time.
  for (;;) {
    const double robotalk_s = next_val_s();
    const double answer_s = probocom_answers_.empty() ? kNever : probocom_answers_.front().t_end_s;
    const auto [byte_s, byte_line] = next_motor_byte();
    const auto [tick_s, tick_line] = next_motor_tick();
    const double edge_s = next_motor_close_edge_s();
    const double close_s = val_closed_ ? val_close_until_s_ : val_next_close_s();
    const double flood_s = next_flood_s();
    const double next = std::min({robotalk_s, answer_s, byte_s, tick_s, next_truth_s_,
                                  next_garbage_s_, close_s, flood_s, next_val_flood_s_, edge_s});
    if (!(next <= t_s)) break;
    if (next == close_s) {
      if (val_closed_) {
        val_closed_ = false;
        stats_.val_reopens.push_back(ValReopen{next, val_all_zero_while_away_, -1});
      } else {
        val_closed_ = true;
        val_all_zero_while_away_ = false;
        ++val_closes_done_;
        ++stats_.val_closures;
        val_close_until_s_ = next + config_.faults.val_close_ms / 1000.0;
      }
    } else if (next == byte_s) {
      MotorLine& m = lines_[byte_line];
      const char c = m.in.front().second;
      m.in.pop_front();
      motor_byte_arrives(m, c, next);
      m.controller.advance(next, m.replies);
    } else if (next == tick_s) {
      lines_[tick_line].controller.advance(next, lines_[tick_line].replies);
    } else if (next == robotalk_s && config_.val_playback) {
      const PlaybackChunk& c = config_.val_playback->chunks[next_playback_++];
      if (!val_closed_) {
        ++stats_.val_frames;
        stats_.val_bytes += c.bytes.size();
        val_out_.push_back(Delivery{c.t_s, c.bytes});
      }
    } else if (next == robotalk_s) {
      emit_val(sensor_.next_frame());
      sensor_.pop_frame();
    } else if (next == answer_s) {
      emit_val(probocom_answers_.front());
      probocom_answers_.pop_front();
    } else if (next == next_garbage_s_) {
      inject_garbage(next);
    } else if (next == flood_s) {
      ++floods_done_;
      ++stats_.controller_floods;
      MotorLine& m = lines_[std::min<std::size_t>(
          static_cast<std::size_t>(std::max(config_.faults.flood_line, 0)), lines_.size() - 1)];
      m.controller.advance(next, m.replies);
      flood_now(m, next, config_.faults.flood_count);
    } else if (next == next_val_flood_s_) {
      emit_flood_frame(next);
    } else if (next == edge_s) {
      t_ = next;  // the motor line is unplugged or back (motor_closed() reads t_)
      for (MotorLine& m : lines_) m.controller.advance(next, m.replies);
    } else {
      for (MotorLine& m : lines_) m.controller.advance(next, m.replies);
      truth_at(next);
      next_truth_s_ += config_.truth_period_s;
    }
    deliver_all_replies();
    observe_commands(next);
    for (MotorLine& m : lines_)
      if (m.flood_in_queue && m.controller.queued() == 0) m.flood_in_queue = false;
  }
  for (MotorLine& m : lines_) m.controller.advance(std::max(t_s, m.controller.time_s()), m.replies);
  deliver_all_replies();
  count_faults();
  t_ = std::max(t_, t_s);
}

namespace {

/// The chunks of `queue` that have fully arrived by now_s, taken out in order.
std::vector<Delivery> take_arrived(std::vector<Delivery>& queue, double now_s) {
  std::vector<Delivery> out;
  auto split = std::stable_partition(queue.begin(), queue.end(),
                                     [&](const Delivery& d) { return d.t_s <= now_s; });
  out.assign(std::make_move_iterator(queue.begin()), std::make_move_iterator(split));
  queue.erase(queue.begin(), split);
  return out;
}

}  // namespace

std::vector<Delivery> DeviceWorld::take_val() { return take_arrived(val_out_, t_); }
std::vector<Delivery> DeviceWorld::take_motor(std::size_t line) {
  return take_arrived(lines_[line].out, t_);
}

WorldStats DeviceWorld::summary() const {
  WorldStats s = stats_;
  for (std::size_t i = 0; i < 3; ++i) s.final_commanded_dps[i] = commanded_dps(drivers::kAxes[i]);
  const ErrorStats e = errors_.stats();
  s.rms_deg = e.rms_deg;
  s.p95_deg = e.p95_deg;
  s.max_deg = e.max_deg;
  s.mean_deg = e.mean_deg;
  s.drift_deg = e.drift_deg;
  s.rms_mm = e.rms_mm;
  s.max_mm = e.max_mm;
  return s;
}

}  // namespace gazed::sim
