#pragma once
// The record of a run (docs/figures.md "The record"): one time series with every signal of
// TR394 7's figures 5-16 and what a user debugging a head needs, the same from gazesim (the
// closed loop), from gazereplay of a capture and so from a live gazed (its record.path capture
// replayed). A row per VAL frame the engine handled (the Engine's record hook, observer.hpp)
// and a row per engine event between frames (phase changes, mode switches, faults). Values a
// row does not have are NaN (written as empty fields). Typed rows here; the CSV text is
// record_csv_*(); the tools write the file.

#include "gazed/engine/engine.hpp"
#include "gazed/kinematics/loc.hpp"

#include <array>
#include <cstddef>
#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace gazed::sim {

/// The record's numeric columns, in CSV order (after t_s, t_pose_s and the text columns row,
/// phase, method, status; `events` is last). Names carry the units.
enum class Col : std::size_t {
  val_x,
  val_y,
  val_z,
  val_o,
  val_a,
  val_t,  ///< the pose VAL reported
  val_vx,
  val_vy,
  val_vz,  ///< its central difference, LAB mm/s
  true_x,
  true_y,
  true_z,
  true_o,
  true_a,
  true_t,  ///< simulator: the true pose then
  true_vx,
  true_vy,
  true_vz,  ///< simulator: its true velocity
  rate_tilt,
  rate_left,
  rate_right,  ///< the method's rate before the PID
  pid_tilt,
  pid_left,
  pid_right,  ///< after the PID (before the limits)
  cmd_tilt,
  cmd_left,
  cmd_right,  ///< the velocity commanded, in force
  sent_tilt,
  sent_left,
  sent_right,  ///< 1: this row's step sent the axis
  angle_tilt,
  angle_left,
  angle_right,  ///< the host's angle (read back/reckoned)
  aim_tilt,
  aim_left,
  aim_right,  ///< the aim at VAL's pose
  aim_rate_tilt,
  aim_rate_left,
  aim_rate_right,  ///< its central difference
  true_angle_tilt,
  true_angle_left,
  true_angle_right,  ///< simulator: the true angles
  gaze_left,
  gaze_right,  ///< the host's view: VAL pose, its angles
  true_gaze_left,
  true_gaze_right,  ///< simulator: the true gaze error
  val_frames,
  val_refused,
  val_rejected,  ///< counts so far
  motor_commands,
  motor_replies,
  motor_faults,
  dead_time_tilt,
  dead_time_left,
  dead_time_right,  ///< issue 16: the dead time in use, ms (configured or learned)
  lag_tilt,
  lag_left,
  lag_right,  ///< the lag in use, ms
  behind_aim_tilt,
  behind_aim_left,
  behind_aim_right,  ///< the head's lag behind the aim (fit over the last 10 s), ms
  count
};
inline constexpr std::size_t kNumCols = static_cast<std::size_t>(Col::count);
inline constexpr std::array<std::string_view, kNumCols> kColNames{"val_x_mm",
                                                                  "val_y_mm",
                                                                  "val_z_mm",
                                                                  "val_o_deg",
                                                                  "val_a_deg",
                                                                  "val_t_deg",
                                                                  "val_vx_mm_s",
                                                                  "val_vy_mm_s",
                                                                  "val_vz_mm_s",
                                                                  "true_x_mm",
                                                                  "true_y_mm",
                                                                  "true_z_mm",
                                                                  "true_o_deg",
                                                                  "true_a_deg",
                                                                  "true_t_deg",
                                                                  "true_vx_mm_s",
                                                                  "true_vy_mm_s",
                                                                  "true_vz_mm_s",
                                                                  "rate_tilt_dps",
                                                                  "rate_left_dps",
                                                                  "rate_right_dps",
                                                                  "pid_tilt_dps",
                                                                  "pid_left_dps",
                                                                  "pid_right_dps",
                                                                  "cmd_tilt_dps",
                                                                  "cmd_left_dps",
                                                                  "cmd_right_dps",
                                                                  "sent_tilt",
                                                                  "sent_left",
                                                                  "sent_right",
                                                                  "angle_tilt_deg",
                                                                  "angle_left_deg",
                                                                  "angle_right_deg",
                                                                  "aim_tilt_deg",
                                                                  "aim_left_deg",
                                                                  "aim_right_deg",
                                                                  "aim_rate_tilt_dps",
                                                                  "aim_rate_left_dps",
                                                                  "aim_rate_right_dps",
                                                                  "true_angle_tilt_deg",
                                                                  "true_angle_left_deg",
                                                                  "true_angle_right_deg",
                                                                  "gaze_left_deg",
                                                                  "gaze_right_deg",
                                                                  "true_gaze_left_deg",
                                                                  "true_gaze_right_deg",
                                                                  "val_frames",
                                                                  "val_refused",
                                                                  "val_rejected",
                                                                  "motor_commands",
                                                                  "motor_replies",
                                                                  "motor_faults",
                                                                  "dead_time_tilt_ms",
                                                                  "dead_time_left_ms",
                                                                  "dead_time_right_ms",
                                                                  "lag_tilt_ms",
                                                                  "lag_left_ms",
                                                                  "lag_right_ms",
                                                                  "behind_aim_tilt_ms",
                                                                  "behind_aim_left_ms",
                                                                  "behind_aim_right_ms"};

/// Column `first` plus `offset` (an axis 0..2, or a VAL component 0..5).
constexpr Col col(Col first, std::size_t offset) {
  return static_cast<Col>(static_cast<std::size_t>(first) + offset);
}

struct RecordRow {
  double t_s = 0;       ///< when the engine handled it, s since the run's start
  double t_pose_s = 0;  ///< when VAL took the pose (NaN: an event row)
  bool sample = false;  ///< a VAL frame's row (else an event row)
  engine::Phase phase = engine::Phase::starting;
  control::Method method = control::Method::predictive;
  std::optional<control::Status> status;  ///< the stabilizer's, on a stepped frame
  std::array<double, kNumCols> v{};       ///< NaN: not in this row
  std::string events;                     ///< "; "-separated
  double& operator[](Col c) { return v[static_cast<std::size_t>(c)]; }
  double operator[](Col c) const { return v[static_cast<std::size_t>(c)]; }
};
using RecordSink = std::function<void(const RecordRow&)>;

/// What only a simulator knows, at a row: the true pose when VAL took it and its velocity, the
/// true angles and gaze error at the row's time.
struct TruthAt {
  kin::Loc loc;
  std::array<double, 3> velocity_mm_s{};
  std::array<double, 3> motor_deg{};
  std::array<double, 2> gaze_deg{};
};
/// (row time, pose time) -> the truth, engine clock.
using TruthProvider = std::function<TruthAt(double t_s, double t_pose_s)>;

/// Turns the engine's frames and events into rows. Install with Engine::set_observer; call
/// after() with the events the shell took after each call into the engine, finish() at the end.
class RunRecorder final : public engine::Observer {
 public:
  /// `t0_s`: the engine time of the run's start (t_s = 0 in the record).
  RunRecorder(const engine::Engine& engine, RecordSink sink, double t0_s = 0,
              TruthProvider truth = {});
  void on_frame(const engine::FrameObservation& frame) override;
  void after(double t_s, const std::vector<engine::LogEvent>& events);
  /// Hands out the rows still held (the last sample's central differences stay NaN).
  void finish();

 private:
  RecordRow row_at(double t_s, double t_pose_s) const;
  void note_phase(RecordRow& row);
  void emit(RecordRow row);

  struct Knot {
    double t_pose_s;
    std::array<double, 3> xyz;
    std::array<double, 3> aim;
  };
  const engine::Engine& engine_;
  RecordSink sink_;
  double t0_s_;
  TruthProvider truth_;
  std::deque<RecordRow> held_;  ///< from the newest pose row on: its differences need the next
  std::optional<Knot> before_;  ///< the pose row before the held one
  std::optional<Knot> held_knot_;
  engine::Phase phase_ = engine::Phase::starting;
};

/// The CSV header line (with its LF) and one row's line.
std::string record_csv_header();
std::string record_csv_line(const RecordRow& row);

}  // namespace gazed::sim
