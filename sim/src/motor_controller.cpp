#include "gazed/sim/motor_controller.hpp"

#include <algorithm>
#include <cmath>

namespace gazed::sim {

using drivers::MotorCommand;
using drivers::MotorReply;

MotorController::MotorController(const MotorControllerConfig& config,
                                 const std::array<double, 3>& initial_deg, double t0_s)
    : config_(config), t_(t0_s) {
  for (std::size_t i = 0; i < 3; ++i)
    axes_[i].angle = std::clamp(initial_deg[i], config_.min_deg[i], config_.max_deg[i]);
}

double MotorController::first_tick_at_or_after(double t) const {
  const double k = std::ceil((t - config_.phase_s) / config_.period_s - 1e-9);
  return config_.phase_s + k * config_.period_s;
}

double MotorController::next_event_s() const { return next_tick_; }

void MotorController::receive(const MotorCommand& command, double t_s,
                              std::vector<TimedReply>& replies) {
  advance(t_s, replies);
  if (static_cast<int>(queue_.size()) >= config_.buffer_size) {
    // PROTOCOLS.md: the ninth command overflows the buffer: all axes stop, FAULT, E3.
    stop_all();
    fault_ = true;
    ++counters_.overflows;
    ++counters_.fault_errors;
    replies.push_back({t_s, MotorReply{MotorReply::Kind::error_fault}});
    return;
  }
  queue_.push_back(command);
  if (queue_.size() == 1) {
    // One command every period: never twice at the tick that just executed one.
    next_tick_ = std::max(first_tick_at_or_after(t_s), last_tick_ + config_.period_s);
  }
}

void MotorController::advance(double t_s, std::vector<TimedReply>& replies) {
  while (!queue_.empty() && next_tick_ <= t_s) {
    const double tick = next_tick_;
    move(tick);
    const MotorCommand c = queue_.front();
    queue_.pop_front();
    replies.push_back({tick, execute(c)});
    last_tick_ = tick;
    next_tick_ = queue_.empty() ? std::numeric_limits<double>::infinity() : tick + config_.period_s;
  }
  move(t_s);
}

void MotorController::stop_all() {
  pending_.clear();
  for (AxisState& a : axes_) {
    a.slewing = false;
    a.command = 0.0;
  }
}

MotorReply MotorController::execute(const MotorCommand& c) {
  ++counters_.executed;
  MotorReply r;
  if (fault_ && c.kind != MotorCommand::Kind::stop && c.kind != MotorCommand::Kind::query) {
    ++counters_.fault_errors;
    r.kind = MotorReply::Kind::error_fault;
    return r;
  }
  const std::size_t i = drivers::axis_index(c.axis);
  switch (c.kind) {
    case MotorCommand::Kind::velocity:
      if (!std::isfinite(c.value) || std::fabs(c.value) > config_.max_velocity_dps) {
        ++counters_.range_errors;
        r.kind = MotorReply::Kind::error_range;
        return r;
      }
      axes_[i].slewing = false;
      if (const double dead = dead_time_at(t_); dead > 0) {
        pending_.push_back({t_ + dead, i, c.value});  // issue 16: the motor's dead time
      } else {
        axes_[i].command = c.value;
      }
      r.kind = MotorReply::Kind::ack;
      return r;
    case MotorCommand::Kind::slew:
      if (!std::isfinite(c.value) || c.value < config_.min_deg[i] || c.value > config_.max_deg[i]) {
        ++counters_.range_errors;
        r.kind = MotorReply::Kind::error_range;
        return r;
      }
      axes_[i].slewing = true;
      axes_[i].slew_target = c.value;
      axes_[i].held = false;
      r.kind = MotorReply::Kind::ack;
      return r;
    case MotorCommand::Kind::position:
      r.kind = MotorReply::Kind::position;
      r.axis = c.axis;
      r.value = std::round(axes_[i].angle * 1000.0) / 1000.0;  // to 0.001°
      if (r.value == 0.0) r.value = 0.0;
      return r;
    case MotorCommand::Kind::stop:
      stop_all();
      fault_ = false;
      r.kind = MotorReply::Kind::ack;
      return r;
    case MotorCommand::Kind::query:
      r.kind = MotorReply::Kind::state;
      r.fault = fault_;
      r.free_slots = config_.buffer_size - static_cast<int>(queue_.size());
      return r;
  }
  r.kind = MotorReply::Kind::error_syntax;
  return r;
}

double MotorController::lag_at(double t_s) const {
  if (!(config_.warmup_s > 0)) return config_.lag_s;
  const double w = 1.0 - std::exp(-std::max(0.0, t_s) / config_.warmup_s);
  return config_.lag_s + (config_.warm_lag_s - config_.lag_s) * w;
}

double MotorController::dead_time_at(double t_s) const {
  if (!(config_.warmup_s > 0)) return config_.dead_time_s;
  const double w = 1.0 - std::exp(-std::max(0.0, t_s) / config_.warmup_s);
  return config_.dead_time_s + (config_.warm_dead_time_s - config_.dead_time_s) * w;
}

void MotorController::move(double t_s) {
  // Commands inside their dead time start at their moment, in order (a slew or a stop since
  // took them out).
  while (!pending_.empty() && pending_.front().t_s <= t_s) {
    const Pending p = pending_.front();
    pending_.pop_front();
    move_to(p.t_s);
    if (!axes_[p.axis].slewing) axes_[p.axis].command = p.dps;
  }
  move_to(t_s);
}

void MotorController::move_to(double t_s) {
  const double dt = t_s - t_;
  if (dt > 0) {
    // The lag's decay over dt is the same for every axis.
    if (config_.warmup_s > 0) {
      const double lag = lag_at(t_);
      decay_dt_ = -1;
      decay_ = lag > 0 ? std::exp(-dt / lag) : 0.0;
    } else if (dt != decay_dt_) {
      decay_dt_ = dt;
      decay_ = config_.lag_s > 0 ? std::exp(-dt / config_.lag_s) : 0.0;
    }
    for (std::size_t i = 0; i < 3; ++i) move_axis(i, dt, decay_);
  }
  t_ = std::max(t_, t_s);
}

void MotorController::move_axis(std::size_t i, double dt, double decay) {
  AxisState& a = axes_[i];
  const double lo = config_.min_deg[i], hi = config_.max_deg[i];
  if (a.slewing) {
    const double distance = a.slew_target - a.angle;
    const double step = config_.slew_dps * dt;
    if (std::fabs(distance) <= step) {
      a.angle = a.slew_target;
      a.velocity = 0;
      a.command = 0;
      a.slewing = false;
    } else {
      a.velocity = std::copysign(config_.slew_dps, distance);
      a.angle += a.velocity * dt;
    }
    return;
  }
  if (a.held) {
    const bool into = (a.angle >= hi && a.command >= 0) || (a.angle <= lo && a.command <= 0);
    if (into) {
      a.velocity = 0;
      return;
    }
    a.held = false;
  }
  const double tau = config_.warmup_s > 0 ? lag_at(t_) : config_.lag_s, vc = a.command,
               v0 = a.velocity, x0 = a.angle;
  auto angle_at = [&](double s) {
    if (tau <= 0) return x0 + vc * s;
    return x0 + vc * s + (v0 - vc) * tau * (1.0 - std::exp(-s / tau));
  };
  // The angle is monotone on either side of the one instant where the velocity may cross zero.
  double s_turn = dt;
  if (tau > 0 && v0 * vc < 0) s_turn = std::min(dt, -tau * std::log(vc / (vc - v0)));
  // It reaches a limit if the angle at the turn or at the end is beyond it; where it stops
  // then is the limit, whenever it got there, and it holds there for the rest of the interval.
  for (double s_end : {s_turn, dt}) {
    const double x_end =
        s_end == dt && tau > 0 ? x0 + vc * dt + (v0 - vc) * tau * (1.0 - decay) : angle_at(s_end);
    if (x_end <= hi && x_end >= lo) continue;
    a.angle = x_end > hi ? hi : lo;
    a.velocity = 0;
    a.command = 0;
    a.held = true;
    ++counters_.limit_stops;
    return;
  }
  if (tau <= 0) {
    a.angle = x0 + vc * dt;
    a.velocity = vc;
  } else {
    a.angle = x0 + vc * dt + (v0 - vc) * tau * (1.0 - decay);
    a.velocity = vc + (v0 - vc) * decay;
  }
}

}  // namespace gazed::sim
