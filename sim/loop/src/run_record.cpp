// The record of a run (run_record.hpp, docs/figures.md "The record").

#include "gazed/sim/run_record.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

namespace gazed::sim {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using Fate = engine::FrameObservation::Fate;

const char* refusal(control::SampleGate::Verdict v) {
  switch (v) {
    case control::SampleGate::Verdict::too_fast: return "refused: faster than an arm moves";
    case control::SampleGate::Verdict::too_sudden: return "refused: a sudden velocity change";
    case control::SampleGate::Verdict::held: return "held: off the prediction, judged by the next";
    case control::SampleGate::Verdict::accepted: break;
  }
  return "refused";
}

void append(std::string& events, std::string_view what) {
  if (!events.empty()) events += "; ";
  events += what;
}

/// The CSV field of a text: quoted when it holds a separator, a quote or a line break.
std::string csv_text(std::string_view s) {
  if (s.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(s);
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c == '\r' || c == '\n' ? ' ' : c;
  }
  return q + "\"";
}

/// Digits after the point per column (units: mm, deg, deg/s, counts).
int digits(Col c) {
  const auto i = static_cast<std::size_t>(c);
  if (i >= static_cast<std::size_t>(Col::sent_tilt) &&
      i <= static_cast<std::size_t>(Col::sent_right))
    return 0;
  if (i >= static_cast<std::size_t>(Col::dead_time_tilt)) return 3;  // ms
  if (i >= static_cast<std::size_t>(Col::val_frames)) return 0;
  if (i >= static_cast<std::size_t>(Col::gaze_left) &&
      i <= static_cast<std::size_t>(Col::true_gaze_right))
    return 6;
  return 5;
}

}  // namespace

RunRecorder::RunRecorder(const engine::Engine& engine, RecordSink sink, double t0_s,
                         TruthProvider truth)
    : engine_(engine),
      sink_(std::move(sink)),
      t0_s_(t0_s),
      truth_(std::move(truth)),
      phase_(engine.phase()) {}

RecordRow RunRecorder::row_at(double t_s, double t_pose_s) const {
  // What every row has: the phase, the method, the counters, the host's angles and commands,
  // the host's gaze error (at the last sample's pose) and, in a simulator, the truth.
  RecordRow r;
  r.v.fill(kNaN);
  r.t_s = t_s - t0_s_;
  r.t_pose_s = std::isfinite(t_pose_s) ? t_pose_s - t0_s_ : kNaN;
  const engine::Status s = engine_.status(t_s);
  r.phase = s.phase;
  r.method = s.mode;
  for (std::size_t a = 0; a < 3; ++a) {
    r[col(Col::cmd_tilt, a)] = s.commanded_dps[a];
    if (s.head_deg) r[col(Col::angle_tilt, a)] = (*s.head_deg)[a];
  }
  r[Col::val_frames] = static_cast<double>(s.val.frames);
  r[Col::val_refused] = static_cast<double>(s.val.ignored_non_finite + s.val.implausible_motion +
                                            s.val.implausible_acceleration);
  r[Col::val_rejected] = static_cast<double>(s.val.line.rejects.total());
  double commands = 0, replies = 0;
  for (const engine::MotorLineStatus& m : s.motor_lines) {
    commands += static_cast<double>(m.events[drivers::MotorLinkEvent::command_sent]);
    replies += static_cast<double>(m.frames() + m.events[drivers::MotorLinkEvent::error_syntax] +
                                   m.events[drivers::MotorLinkEvent::error_range] +
                                   m.events[drivers::MotorLinkEvent::error_fault]);
  }
  r[Col::motor_commands] = commands;
  r[Col::motor_replies] = replies;
  r[Col::motor_faults] = static_cast<double>(s.motor_faults);
  for (std::size_t a = 0; a < 3; ++a) {
    const engine::AxisTimingStatus& t = s.timing[a];
    r[col(Col::dead_time_tilt, a)] = t.dead_time_used_s * 1e3;
    r[col(Col::lag_tilt, a)] = t.lag_used_s * 1e3;
    if (t.lag_behind_aim_s) r[col(Col::behind_aim_tilt, a)] = *t.lag_behind_aim_s * 1e3;
  }
  if (truth_) {
    const TruthAt t = truth_(t_s, std::isfinite(t_pose_s) ? t_pose_s : t_s);
    const std::array<double, 6> loc = t.loc.to_val();
    for (std::size_t i = 0; i < 6; ++i) r[col(Col::true_x, i)] = loc[i];
    for (std::size_t i = 0; i < 3; ++i) {
      r[col(Col::true_vx, i)] = t.velocity_mm_s[i];
      r[col(Col::true_angle_tilt, i)] = t.motor_deg[i];
    }
    r[Col::true_gaze_left] = t.gaze_deg[0];
    r[Col::true_gaze_right] = t.gaze_deg[1];
  }
  return r;
}

void RunRecorder::note_phase(RecordRow& row) {
  if (row.phase == phase_) return;
  append(row.events, std::string("phase ") + engine::to_string(row.phase));
  phase_ = row.phase;
}

void RunRecorder::on_frame(const engine::FrameObservation& f) {
  RecordRow r = row_at(f.t_now_s, f.t_sample_s - f.age_s);
  r.sample = true;
  if (f.fate == Fate::non_finite) append(r.events, "refused: non-finite location");
  if (f.fate == Fate::refused) append(r.events, refusal(f.verdict));
  if (f.step) {
    const control::StepResult& s = *f.step;
    r.status = s.status;
    for (std::size_t a = 0; a < 3; ++a) {
      r[col(Col::rate_tilt, a)] = kin::rad_to_deg(s.method_rate_rad_s[a]);
      r[col(Col::pid_tilt, a)] = kin::rad_to_deg(s.pid_rad_s[a]);
      r[col(Col::sent_tilt, a)] = s.axes[a].send ? 1.0 : 0.0;
    }
  }
  note_phase(r);
  if (!f.loc) {
    emit(std::move(r));
    return;
  }
  const std::array<double, 6> loc = f.loc->to_val();
  for (std::size_t i = 0; i < 6; ++i) r[col(Col::val_x, i)] = loc[i];
  // The aim at VAL's pose and the host's gaze error there (HeadModel::optic_axis_error).
  const kin::HeadModel& head = engine_.stabilizer().head();
  const kin::Vec3 target = engine_.stabilizer().target_at(f.t_sample_s - f.age_s);
  const kin::AimResult aim = head.aim(*f.loc, target);
  if (aim.ok()) {
    r[Col::aim_tilt] = kin::rad_to_deg(aim.angles.tilt);
    r[Col::aim_left] = kin::rad_to_deg(aim.angles.pan_left);
    r[Col::aim_right] = kin::rad_to_deg(aim.angles.pan_right);
  }
  if (std::isfinite(r[Col::angle_tilt]) && engine_.stabilizer().has_target()) {
    const kin::HeadAngles angles{kin::deg_to_rad(r[Col::angle_tilt]),
                                 kin::deg_to_rad(r[Col::angle_left]),
                                 kin::deg_to_rad(r[Col::angle_right])};
    r[Col::gaze_left] =
        kin::rad_to_deg(head.optic_axis_error(*f.loc, angles, kin::Side::left, target));
    r[Col::gaze_right] =
        kin::rad_to_deg(head.optic_axis_error(*f.loc, angles, kin::Side::right, target));
  }
  if (f.fate == Fate::non_finite || f.fate == Fate::refused) {
    emit(std::move(r));  // not a pose of the arm: no differences through it
    return;
  }
  // A new pose: the held one's central differences (TR394 7's velocity "calculated from the
  // locations feedback from VAL"), then it goes out with the event rows behind it.
  const Knot now{r.t_pose_s,
                 {loc[0], loc[1], loc[2]},
                 {r[Col::aim_tilt], r[Col::aim_left], r[Col::aim_right]}};
  if (held_knot_ && before_ && !held_.empty()) {
    RecordRow& h = held_.front();
    const double dt = now.t_pose_s - before_->t_pose_s;
    for (std::size_t i = 0; i < 3; ++i) {
      h[col(Col::val_vx, i)] = (now.xyz[i] - before_->xyz[i]) / dt;
      h[col(Col::aim_rate_tilt, i)] = (now.aim[i] - before_->aim[i]) / dt;
    }
  }
  while (!held_.empty()) {
    sink_(held_.front());
    held_.pop_front();
  }
  before_ = held_knot_;
  held_knot_ = now;
  held_.push_back(std::move(r));
}

void RunRecorder::after(double t_s, const std::vector<engine::LogEvent>& events) {
  if (events.empty() && engine_.phase() == phase_) return;
  RecordRow r = row_at(t_s, kNaN);
  note_phase(r);
  for (const engine::LogEvent& e : events) append(r.events, e.message);
  emit(std::move(r));
}

void RunRecorder::emit(RecordRow row) {
  if (held_.empty()) {
    sink_(row);
  } else {
    held_.push_back(std::move(row));
  }
}

void RunRecorder::finish() {
  while (!held_.empty()) {
    sink_(held_.front());
    held_.pop_front();
  }
  before_.reset();
  held_knot_.reset();
}

std::string record_csv_header() {
  std::string h = "t_s,t_pose_s,row,phase,method,status";
  for (std::string_view n : kColNames) (h += ',') += n;
  return h + ",events\n";
}

std::string record_csv_line(const RecordRow& r) {
  std::string line;
  line.reserve(512);
  char buf[64];
  const auto number = [&](double v, int d) {
    line += ',';
    if (!std::isfinite(v)) return;  // not in this row: an empty field
    std::snprintf(buf, sizeof buf, "%.*f", d, v);
    line += buf;
  };
  std::snprintf(buf, sizeof buf, "%.6f", r.t_s);
  line += buf;
  number(r.t_pose_s, 6);
  line += r.sample ? ",sample," : ",event,";
  line += engine::to_string(r.phase);
  line += ',';
  line += control::to_string(r.method);
  line += ',';
  if (r.status) line += csv_text(control::to_string(*r.status));
  for (std::size_t i = 0; i < kNumCols; ++i) number(r.v[i], digits(static_cast<Col>(i)));
  line += ',';
  line += csv_text(r.events);
  line += '\n';
  return line;
}

}  // namespace gazed::sim
