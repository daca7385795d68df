#include "gazed/control/history.hpp"

#include "gazed/control/so3.hpp"

#include <algorithm>

namespace gazed::control {

void PoseHistory::push(double t_s, const kin::Loc& loc) {
  StampedPose p;
  p.t_s = t_s;
  p.loc = loc;
  p.position_lab = kin::lab_position(loc);
  p.lab_from_tool = kin::lab_from_tool_rotation(loc.o, loc.a, loc.t);
  ring_.push(p);
}

PoseRate PoseHistory::rate(std::size_t window) const {
  PoseRate r;
  if (ring_.size() < 2 || window == 0) return r;
  const std::size_t span = std::min(window, ring_.size() - 1);
  const StampedPose& now = ring_.back(0);
  const StampedPose& then = ring_.back(span);
  const double dt = now.t_s - then.t_s;
  if (!(dt > 0)) return r;
  r.span = span;
  r.dt_s = dt;
  r.velocity_lab_mm_s = (now.position_lab - then.position_lab) / dt;
  // R_now = exp([w dt]x) R_then: the LAB-frame rotation that carries the older orientation
  // onto the newer one.
  r.angular_velocity_lab = so3_log(now.lab_from_tool * then.lab_from_tool.transpose()) / dt;
  return r;
}

double PoseHistory::mean_interval_s(std::size_t window) const {
  if (ring_.size() < 2 || window == 0) return 0;
  const std::size_t span = std::min(window, ring_.size() - 1);
  const double dt = ring_.back(0).t_s - ring_.back(span).t_s;
  return dt > 0 ? dt / static_cast<double>(span) : 0.0;
}

}  // namespace gazed::control
