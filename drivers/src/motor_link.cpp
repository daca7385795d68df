#include "gazed/drivers/motor_link.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gazed::drivers {

namespace {

std::int64_t limit_thousandths(double limit) {
  // Rounded down, so that a value clamped to the limit never exceeds it on the wire.
  return static_cast<std::int64_t>(std::floor(limit * 1000.0 + 1e-6));
}

bool positive_finite_below(double v, double max) { return std::isfinite(v) && v > 0 && v < max; }

/// Which replies can answer a command (PROTOCOLS.md: K to V, A, S; P<axis> to P<axis>; Q to Q;
/// E1 to anything; E2 to a value beyond the limits; E3 to all but S).
bool can_answer(MotorCommand::Kind kind, Axis axis, const MotorReply& r) {
  using K = MotorReply::Kind;
  switch (kind) {
    case MotorCommand::Kind::velocity:
    case MotorCommand::Kind::slew:
      return r.kind == K::ack || r.kind == K::error_syntax || r.kind == K::error_range ||
             r.kind == K::error_fault;
    case MotorCommand::Kind::position:
      return (r.kind == K::position && r.axis == axis) || r.kind == K::error_syntax ||
             r.kind == K::error_fault;
    case MotorCommand::Kind::query:
      return r.kind == K::state || r.kind == K::error_syntax || r.kind == K::error_fault;
    case MotorCommand::Kind::stop: return r.kind == K::ack || r.kind == K::error_syntax;
  }
  return false;
}

bool is_motion(MotorCommand::Kind k) {
  return k == MotorCommand::Kind::velocity || k == MotorCommand::Kind::slew;
}

}  // namespace

std::optional<std::string> validate(const MotorLinkConfig& c) {
  if (c.axes.empty()) return std::string("motor link: axes is empty");
  if (c.buffer_size < 1 || c.buffer_size > MotorLink::kMaxBufferSize) {
    return "motor link: buffer_size must be in [1, " + std::to_string(MotorLink::kMaxBufferSize) +
           "], got " + std::to_string(c.buffer_size);
  }
  if (c.window < 1 || c.window > c.buffer_size) {
    return "motor link: window must be in [1, buffer_size = " + std::to_string(c.buffer_size) +
           "], got " + std::to_string(c.window);
  }
  // A live controller empties a full buffer in buffer_size * 5 ms; 50 ms more covers a command
  // and its reply on a 9600-baud wire.
  const double min_timeout_s = c.buffer_size * kMotorCommandPeriodS + 0.05;
  if (!std::isfinite(c.reply_timeout_s) || c.reply_timeout_s < min_timeout_s ||
      c.reply_timeout_s > 60) {
    return "motor link: reply_timeout_s must be in [" + std::to_string(min_timeout_s) +
           ", 60], got " + std::to_string(c.reply_timeout_s);
  }
  if (!std::isfinite(c.position_period_s) || c.position_period_s < 0 ||
      (c.position_period_s > 0 && c.position_period_s < 0.005)) {
    return "motor link: position_period_s must be 0 (off) or at least 0.005, got " +
           std::to_string(c.position_period_s);
  }
  if (!positive_finite_below(c.limits.tilt_deg, 360.0))
    return "motor link: limits.tilt_deg must be in (0, 360)";
  if (!positive_finite_below(c.limits.pan_deg, 360.0))
    return "motor link: limits.pan_deg must be in (0, 360)";
  if (!positive_finite_below(c.limits.velocity_dps, kMotorValueLimit)) {
    return "motor link: limits.velocity_dps must be in (0, 100000)";
  }
  return std::nullopt;
}

MotorLink::MotorLink(const MotorLinkConfig& config)
    : config_(config),
      velocity_limit_thousandths_(limit_thousandths(config.limits.velocity_dps)),
      timing_(config.timing) {
  angle_limit_thousandths_[axis_index(Axis::tilt)] = limit_thousandths(config.limits.tilt_deg);
  angle_limit_thousandths_[axis_index(Axis::left)] = limit_thousandths(config.limits.pan_deg);
  angle_limit_thousandths_[axis_index(Axis::right)] = limit_thousandths(config.limits.pan_deg);
}

std::optional<std::string> MotorLink::retune(double position_period_s, const LinkLimits& limits) {
  MotorLinkConfig next = config_;
  next.position_period_s = position_period_s;
  next.limits = limits;
  if (auto e = validate(next)) return e;
  const bool was_off = config_.position_period_s <= 0;
  config_ = next;
  velocity_limit_thousandths_ = limit_thousandths(limits.velocity_dps);
  angle_limit_thousandths_[axis_index(Axis::tilt)] = limit_thousandths(limits.tilt_deg);
  angle_limit_thousandths_[axis_index(Axis::left)] = limit_thousandths(limits.pan_deg);
  angle_limit_thousandths_[axis_index(Axis::right)] = limit_thousandths(limits.pan_deg);
  // Read-backs turned on: due at the next poll, as at the first one (the stored times are from
  // when they were off).
  if (was_off) started_ = false;
  for (Axis a : kAxes) {
    Motion& m = motion_[axis_index(a)];
    if (!m.pending) continue;
    const std::int64_t limit = m.kind == MotorCommand::Kind::velocity
                                   ? velocity_limit_thousandths_
                                   : angle_limit_thousandths_[axis_index(a)];
    m.thousandths = std::clamp(m.thousandths, -limit, limit);
  }
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------
// Requests

MotorRequest MotorLink::set_velocity(Axis axis, double velocity_dps) {
  return request_motion(axis, MotorCommand::Kind::velocity, velocity_dps);
}

MotorRequest MotorLink::slew_to(Axis axis, double angle_deg) {
  return request_motion(axis, MotorCommand::Kind::slew, angle_deg);
}

MotorRequest MotorLink::request_motion(Axis axis, MotorCommand::Kind kind, double value) {
  if (!config_.axes.contains(axis)) {
    events_.add(MotorLinkEvent::refused_axis);
    return MotorRequest::refused;
  }
  if (!std::isfinite(value)) {
    events_.add(MotorLinkEvent::refused_non_finite);
    return MotorRequest::refused;
  }
  bool clamped = false;
  const std::int64_t t = limited_thousandths(axis, kind, value, clamped);
  if (clamped)
    events_.add(kind == MotorCommand::Kind::velocity ? MotorLinkEvent::velocity_clamped
                                                     : MotorLinkEvent::angle_clamped);
  return queue_motion(axis, kind, t);
}

std::int64_t MotorLink::limited_thousandths(Axis axis, MotorCommand::Kind kind, double value,
                                            bool& clamped) const {
  const std::int64_t limit = kind == MotorCommand::Kind::velocity
                                 ? velocity_limit_thousandths_
                                 : angle_limit_thousandths_[axis_index(axis)];
  clamped = std::fabs(value) * 1000.0 > static_cast<double>(limit);
  if (clamped) return value > 0 ? limit : -limit;
  const std::int64_t t = std::llround(value * 1000.0);  // the rounding rule of to_thousandths
  return std::clamp(t, -limit, limit);
}

double MotorLink::slew_destination_deg(Axis axis, double angle_deg, bool* clamped) const {
  bool cut = false;
  const double to = std::isfinite(angle_deg)
                        ? static_cast<double>(
                              limited_thousandths(axis, MotorCommand::Kind::slew, angle_deg, cut)) /
                              1000.0
                        : std::numeric_limits<double>::quiet_NaN();
  if (clamped) *clamped = cut;
  return to;
}

MotorRequest MotorLink::queue_motion(Axis axis, MotorCommand::Kind kind, std::int64_t thousandths) {
  Motion& m = motion_[axis_index(axis)];
  const Velocity& v = velocity_[axis_index(axis)];
  if (kind == MotorCommand::Kind::velocity && config_.suppress_repeats && v.known &&
      v.thousandths == thousandths) {
    if (m.pending) {  // an unsent change is overtaken by a return to the velocity in effect
      m.pending = false;
      events_.add(MotorLinkEvent::velocity_replaced);
    }
    events_.add(MotorLinkEvent::velocity_unchanged);
    return MotorRequest::unchanged;
  }
  if (m.pending) {
    events_.add(MotorLinkEvent::velocity_replaced);  // keeps its place in line
  } else {
    m.pending = true;
    m.seq = next_seq_++;
  }
  m.kind = kind;
  m.thousandths = thousandths;
  return MotorRequest::queued;
}

void MotorLink::stop() {
  for (std::size_t i = 0; i < 3; ++i) {
    if (motion_[i].pending) events_.add(MotorLinkEvent::discarded_by_stop);
    if (position_[i].pending) events_.add(MotorLinkEvent::discarded_by_stop);
    motion_[i].pending = false;
    position_[i].pending = false;
  }
  if (query_.pending) events_.add(MotorLinkEvent::discarded_by_stop);
  query_.pending = false;
  stop_pending_ = true;
}

void MotorLink::request_state() {
  if (query_.pending) return;
  query_.pending = true;
  query_.seq = next_seq_++;
}

// ---------------------------------------------------------------------------------------------
// Output

void MotorLink::pop_oldest() {
  in_flight_head_ = (in_flight_head_ + 1) % in_flight_.size();
  --in_flight_size_;
}

void MotorLink::clear_in_flight() {
  in_flight_head_ = 0;
  in_flight_size_ = 0;
}

void MotorLink::forget_velocities() {
  for (auto& v : velocity_) v.known = false;
}

std::optional<MotorLine> MotorLink::send(Sent s) {
  const auto line = encode_motor_command_thousandths(s.kind, s.axis, s.thousandths);
  if (!line) return std::nullopt;  // unreachable: values are clamped within validated limits
  s.arrival_s = timing_.on_sent(s.sent_s, line->size());
  in_flight_[(in_flight_head_ + in_flight_size_) % in_flight_.size()] = s;
  ++in_flight_size_;
  events_.add(MotorLinkEvent::command_sent);
  if (s.kind == MotorCommand::Kind::velocity) velocity_[axis_index(s.axis)] = {true, s.thousandths};
  if (s.kind == MotorCommand::Kind::slew) velocity_[axis_index(s.axis)].known = false;
  return line;
}

void MotorLink::check_timeout(double now_s) {
  if (in_flight_size_ == 0 || now_s - oldest().sent_s < config_.reply_timeout_s) return;
  events_.add(MotorLinkEvent::reply_timeout);
  if (state_ == MotorLinkState::stopping) stop_pending_ = true;  // the S may be lost: again later
  state_ = MotorLinkState::unresponsive;
  clear_in_flight();
  forget_velocities();
}

void MotorLink::schedule_read_backs(double now_s) {
  if (config_.position_period_s <= 0) return;
  for (Axis a : kAxes) {
    const std::size_t i = axis_index(a);
    if (!config_.axes.contains(a) || now_s < next_read_back_s_[i]) continue;
    if (!position_[i].pending) {
      position_[i].pending = true;
      position_[i].seq = next_seq_++;
    }
    const double behind = std::floor((now_s - next_read_back_s_[i]) / config_.position_period_s);
    next_read_back_s_[i] += (behind + 1.0) * config_.position_period_s;
    if (next_read_back_s_[i] <= now_s) next_read_back_s_[i] = now_s + config_.position_period_s;
  }
}

std::optional<MotorLine> MotorLink::poll(double now_s) {
  if (!started_) {
    started_ = true;
    next_read_back_s_.fill(now_s);
  }
  check_timeout(now_s);
  schedule_read_backs(now_s);

  if (state_ == MotorLinkState::unresponsive) {
    if (in_flight_size_ > 0) return std::nullopt;
    return send(Sent{MotorCommand::Kind::query, Axis::tilt, 0, now_s, true});
  }
  if (in_flight_size_ >= static_cast<std::size_t>(config_.window)) return std::nullopt;
  if (stop_pending_) {
    stop_pending_ = false;
    state_ = MotorLinkState::stopping;
    return send(Sent{MotorCommand::Kind::stop, Axis::tilt, 0, now_s, false});
  }
  if (state_ != MotorLinkState::ok) return std::nullopt;

  // The oldest queued item goes first.
  constexpr std::uint64_t none = std::numeric_limits<std::uint64_t>::max();
  std::uint64_t best = none;
  Sent next;
  for (Axis a : kAxes) {
    const std::size_t i = axis_index(a);
    if (motion_[i].pending && motion_[i].seq < best) {
      best = motion_[i].seq;
      next = Sent{motion_[i].kind, a, motion_[i].thousandths, now_s, false};
    }
    if (position_[i].pending && position_[i].seq < best) {
      best = position_[i].seq;
      next = Sent{MotorCommand::Kind::position, a, 0, now_s, false};
    }
  }
  if (query_.pending && query_.seq < best) {
    best = query_.seq;
    next = Sent{MotorCommand::Kind::query, Axis::tilt, 0, now_s, false};
  }
  if (best == none) return std::nullopt;
  switch (next.kind) {
    case MotorCommand::Kind::velocity:
    case MotorCommand::Kind::slew: motion_[axis_index(next.axis)].pending = false; break;
    case MotorCommand::Kind::position: position_[axis_index(next.axis)].pending = false; break;
    case MotorCommand::Kind::query: query_.pending = false; break;
    case MotorCommand::Kind::stop: break;
  }
  return send(next);
}

void MotorLink::predict_execution_s(double now_s, const std::array<std::size_t, 3>& bytes,
                                    std::array<double, 3>& execution_s) const {
  // The commands in flight run in order; each frees its window slot when its answer is back.
  // A K is 3 bytes; a P or Q answer is taken at its longest usual length ("PL -12.345\r\n").
  const double byte_s = config_.timing.byte_s;
  std::array<double, kMaxBufferSize + 3> answered_s{};
  std::size_t n = 0;
  double previous = timing_.last_execution_s();
  for (std::size_t k = 0; k < in_flight_size_; ++k) {
    const Sent& s = in_flight_[(in_flight_head_ + k) % in_flight_.size()];
    previous = timing_.execution_after(s.arrival_s, previous);
    const bool long_answer =
        s.kind == MotorCommand::Kind::position || s.kind == MotorCommand::Kind::query;
    answered_s[n++] = previous + (long_answer ? 12.0 : 3.0) * byte_s;
  }
  double line_free = timing_.line_free_s();
  const std::size_t window = static_cast<std::size_t>(config_.window);
  for (Axis a : kAxes) {
    if (!config_.axes.contains(a)) continue;
    const std::size_t i = axis_index(a);
    const double slot = n >= window ? answered_s[n - window] : now_s;
    const double sent = std::max({now_s, line_free, slot});
    line_free = sent + static_cast<double>(bytes[i]) * byte_s;
    previous = timing_.execution_after(line_free, previous);
    execution_s[i] = previous;
    answered_s[n++] = previous + 3.0 * byte_s;
  }
}

double MotorLink::next_deadline_s() const {
  if (!started_) return 0.0;  // due at once, and finite (a timer can be set on it)
  double t = std::numeric_limits<double>::infinity();
  if (in_flight_size_ > 0) t = oldest().sent_s + config_.reply_timeout_s;
  if (config_.position_period_s > 0) {
    for (Axis a : kAxes) {
      if (config_.axes.contains(a)) t = std::min(t, next_read_back_s_[axis_index(a)]);
    }
  }
  return t;
}

// ---------------------------------------------------------------------------------------------
// Input

std::optional<MotorLinkReport> MotorLink::push(char byte, double now_s) {
  const auto reply = decoder_.push(byte);
  ++reply_bytes_;
  if (!decoder_.last_ended_line()) return std::nullopt;
  const std::size_t bytes = std::exchange(reply_bytes_, 0);
  if (reply) return handle_reply(*reply, now_s, bytes);
  events_.add(MotorLinkEvent::invalid_reply);
  // Its bytes held the controller's line all the same.
  timing_.on_reply(now_s, bytes, in_flight_size_ > 0 ? oldest().arrival_s : now_s);
  // A garbled line is taken as the answer of the oldest command (whatever it said), so that
  // the count of unanswered commands stays in step with the controller.
  if (in_flight_size_ > 0 && state_ != MotorLinkState::unresponsive) {
    const Sent answered = oldest();
    pop_oldest();
    if (is_motion(answered.kind)) velocity_[axis_index(answered.axis)].known = false;
    if (answered.kind == MotorCommand::Kind::stop) resend_stop();
  }
  return std::nullopt;
}

void MotorLink::resend_stop() {
  // An S answered by anything but K may not have been executed: send it again rather than
  // wait for a K that cannot come.
  if (state_ != MotorLinkState::stopping) return;
  stop_pending_ = true;
  state_ = MotorLinkState::fault;
}

std::optional<MotorLinkReport> MotorLink::enter_fault(const Sent& answered, const MotorReply& reply,
                                                      double now_s) {
  if (state_ == MotorLinkState::stopping || state_ == MotorLinkState::fault) return std::nullopt;
  state_ = MotorLinkState::fault;
  forget_velocities();
  events_.add(MotorLinkEvent::fault_entered);
  MotorLinkReport r;
  r.kind = MotorLinkReport::Kind::fault;
  r.command = MotorCommand{answered.kind, answered.axis,
                           static_cast<double>(answered.thousandths) / 1000.0};
  r.reply = reply;
  r.sent_s = answered.sent_s;
  r.received_s = now_s;
  return r;
}

std::optional<MotorLinkReport> MotorLink::handle_reply(const MotorReply& reply, double now_s,
                                                       std::size_t bytes) {
  using K = MotorReply::Kind;
  if (in_flight_size_ == 0) {
    events_.add(MotorLinkEvent::unsolicited_reply);
    timing_.on_reply(now_s, bytes, now_s);
    return std::nullopt;
  }
  const Sent answered = oldest();
  MotorLinkReport report;
  report.command = MotorCommand{answered.kind, answered.axis,
                                static_cast<double>(answered.thousandths) / 1000.0};
  report.reply = reply;
  report.sent_s = answered.sent_s;
  report.received_s = now_s;
  const ControllerTiming::Execution ran = timing_.on_reply(now_s, bytes, answered.arrival_s);
  report.executed_s = ran.t_s;
  report.executed_exact = ran.exact;

  if (state_ == MotorLinkState::unresponsive) {
    // Only the probe's answer ends a recovery: a Q reply, or E3 from a controller in FAULT
    // (which answers E3 to everything but S). Anything else answers an older, forgotten command.
    if (!answered.probe || (reply.kind != K::state && reply.kind != K::error_fault)) {
      events_.add(MotorLinkEvent::late_reply);
      return std::nullopt;
    }
    events_.add(reply.kind == K::state ? MotorLinkEvent::state_reply : MotorLinkEvent::error_fault);
    events_.add(MotorLinkEvent::recovered);
    clear_in_flight();
    state_ = MotorLinkState::ok;
    if (reply.kind == K::error_fault || reply.fault) return enter_fault(answered, reply, now_s);
    report.kind = MotorLinkReport::Kind::recovered;
    return report;
  }

  if (!can_answer(answered.kind, answered.axis, reply)) {
    events_.add(MotorLinkEvent::late_reply);
    return std::nullopt;
  }
  pop_oldest();
  const std::size_t i = axis_index(answered.axis);
  switch (reply.kind) {
    case K::ack:
      events_.add(MotorLinkEvent::ack);
      if (answered.kind == MotorCommand::Kind::stop) {
        for (auto& v : velocity_) v = {true, 0};  // S: every axis at velocity 0
        if (state_ == MotorLinkState::stopping) state_ = MotorLinkState::ok;
      }
      if (answered.kind != MotorCommand::Kind::velocity) return std::nullopt;
      report.kind = MotorLinkReport::Kind::executed;
      return report;
    case K::position:
      events_.add(MotorLinkEvent::position_reply);
      report.kind = MotorLinkReport::Kind::angle;
      return report;
    case K::state:
      events_.add(MotorLinkEvent::state_reply);
      if (reply.fault) return enter_fault(answered, reply, now_s);
      report.kind = MotorLinkReport::Kind::state;
      return report;
    case K::error_syntax:
      events_.add(MotorLinkEvent::error_syntax);
      if (is_motion(answered.kind)) velocity_[i].known = false;
      if (answered.kind == MotorCommand::Kind::stop) resend_stop();
      report.kind = MotorLinkReport::Kind::syntax_error;
      return report;
    case K::error_range:
      events_.add(MotorLinkEvent::error_range);
      if (is_motion(answered.kind)) velocity_[i].known = false;
      report.kind = MotorLinkReport::Kind::range_error;
      return report;
    case K::error_fault:
      events_.add(MotorLinkEvent::error_fault);
      return enter_fault(answered, reply, now_s);
  }
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------

MotorLinkConfig MotorLinks::config_for(MotorTopology topology, const MotorLinkConfig& base,
                                       std::size_t line) {
  MotorLinkConfig c = base;
  c.axes = topology == MotorTopology::shared_line ? AxisSet::all() : AxisSet::only(kAxes[line]);
  return c;
}

MotorLinks::MotorLinks(MotorTopology topology, const MotorLinkConfig& base)
    : topology_(topology),
      links_{MotorLink(config_for(topology, base, 0)), MotorLink(config_for(topology, base, 1)),
             MotorLink(config_for(topology, base, 2))} {}

void MotorLinks::stop() {
  for (std::size_t i = 0; i < line_count(); ++i) links_[i].stop();
}

std::optional<std::string> MotorLinks::retune(double position_period_s, const LinkLimits& limits) {
  for (std::size_t i = 0; i < line_count(); ++i)
    if (auto e = links_[i].retune(position_period_s, limits)) return e;
  return std::nullopt;
}

}  // namespace gazed::drivers
