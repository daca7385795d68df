// Engine::status: the parts' state as one typed Status (status.hpp).

#include "gazed/engine/engine.hpp"

#include <cmath>

namespace gazed::engine {

Status Engine::status(double t_s) const {
  Status s;
  s.phase = phase();
  s.phase_reason = supervisor_.phase_reason();
  s.mode = stabilizer_.method();
  s.target_lab_mm = stabilizer_.target_at(t_s);
  s.target_velocity_lab_mm_s = stabilizer_.target_velocity_at(t_s);
  if (const auto& last = gate_.last())
    s.last_sample = SampleStatus{last->loc.to_val(), last_kind_, (t_s - last->t_s) * 1000.0};
  const auto present = supervisor_.present_motor_deg(t_s);
  const auto& offsets = supervisor_.calibration_offsets_deg();
  std::array<double, 3> head{};
  bool known = true;
  for (std::size_t i = 0; i < 3; ++i) {
    head[i] = present[i] - offsets[i];
    known &= std::isfinite(head[i]);
  }
  if (known) s.head_deg = head;
  if (const control::StepResult& r = stabilizer_.last(); r.status == control::Status::ok)
    s.aim_error_deg = std::array<double, 3>{kin::rad_to_deg(r.aim_rad[0] - r.motor_rad[0]),
                                            kin::rad_to_deg(r.aim_rad[1] - r.motor_rad[1]),
                                            kin::rad_to_deg(r.aim_rad[2] - r.motor_rad[2])};
  s.commanded_dps = supervisor_.commanded_dps();
  s.calibration_offsets_deg = offsets;
  s.timing_learned = stabilizer_.config().learn_timing;
  for (kin::Axis a : kin::kAxes) {
    const std::size_t i = kin::axis_index(a);
    AxisTimingStatus& t = s.timing[i];
    t.identified = stabilizer_.timing_learner().axes[i].estimate();
    t.dead_time_used_s = stabilizer_.dead_time_s(a);
    t.lag_used_s = stabilizer_.lag_s(a);
    if (const double l = stabilizer_.timing_learner().lag_behind_aim[i].lag_s(); std::isfinite(l))
      t.lag_behind_aim_s = l;
  }
  s.stabilizer_status = stabilizer_.last().status;
  s.val.frames = gate_.accepted();
  s.val.ignored_non_finite = samples_ignored_;
  s.val.implausible_motion = gate_.refused_too_fast();
  s.val.implausible_acceleration = gate_.refused_too_sudden();
  s.val.inconsistent = gate_.refused_inconsistent();
  s.val.confirmed_late = gate_.confirmed_late();
  s.val.line = ingest_.counters();
  for (std::size_t i = 0; i < links_.line_count(); ++i) {
    const drivers::MotorLink& link = links_.line(i);
    s.motor_lines.push_back(MotorLineStatus{port_name(i + 1), link.state(), link.unanswered(),
                                            link.events(), link.reply_rejections(),
                                            supervisor_.line_up(i + 1)});
  }
  s.motor_faults = supervisor_.motor_faults();
  s.aims = supervisor_.aims();
  s.last_error = log_.last_error();
  s.latency = latency_;
  s.motor_wait = motor_wait_;
  if (tracker_.active() || tracker_.refused() > 0) s.tracker = tracker_status(t_s);
  return s;
}

}  // namespace gazed::engine
