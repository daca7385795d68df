#pragma once
// The closed loop (ARCHITECTURE.md, floor 3): gazed's own Engine (engine/) against the simulated
// devices (DeviceWorld, sim/devices/) at the byte level, on a virtual event clock: the bytes
// the ptys carry, without the ptys. The only host of the simulator: gazesim, the daemon's tests
// and the acceptance tests all run this, so every figure the simulator gives is one of gazed.
//
// Event driven and deterministic: the same options give the same bytes, bit for bit. The loop
// wakes at the world's next output (a byte on a line, a controller tick; the world takes its
// truth samples lazily, docs: DeviceWorld::next_output_s) or at the engine's next deadline,
// whichever is first; between them nothing the host or the controller can see changes.

#include "gazed/config/config.hpp"
#include "gazed/engine/engine.hpp"
#include "gazed/sim/device_world.hpp"
#include "gazed/sim/rng.hpp"
#include "gazed/sim/run_record.hpp"

#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace gazed::sim {

/// At t_s the operator switches the method (stabilization.mode by Engine::reload: bumpless).
struct ModeSwitch {
  double t_s = 0;
  control::Method mode = control::Method::predictive;
};

struct LoopOptions {
  /// What gazed runs (a validated configuration: config::defaults() or the loader's).
  config::Config config = config::defaults();
  /// The world; its geometry is also the engine's (EngineSetup::geometry).
  DeviceWorldConfig world{};
  /// The operator gives the scenario's targets (Scenario::target_events) as `gazectl` would,
  /// by reload of stabilization.target_lab_mm and target_velocity_lab_mm_s at their times;
  /// the first (t = 0) replaces the configuration's target before the start.
  bool scenario_targets = false;
  /// Ground truth is counted only from the moment the engine is first on target (stabilizing;
  /// and not before world.truth_from_s): the start-up (read-backs, aim slew) is excluded.
  bool truth_from_ready = false;
  /// Method switches, in any order.
  std::vector<ModeSwitch> switches;
  /// The host reads each VAL delivery late by a uniform [0, read_jitter_s] (a busy host;
  /// drawn from world.seed), never out of order.
  double read_jitter_s = 0;
  /// Keep every byte the engine writes to the motor line (motor_tx()); off for long runs.
  bool keep_motor_tx = true;
  /// The engine's calibration (EngineSetup): its offsets at the start and `zero`'s saver.
  std::array<double, 3> calibration_offsets_deg{};
  engine::CalibrationSaver save_calibration;
};

/// Why the options cannot run (a world the simulator does not have); empty when they can.
/// The configuration is gazed's business: one the engine refuses makes it fail at the start
/// (Phase::failed, Engine::fatal_error()), as gazed does.
std::string check(const LoopOptions& options);

/// One ground-truth sample and the host's state at that moment.
struct TruthRecord {
  double t_s = 0;
  std::array<double, 2> error_deg{};  ///< left, right camera
  std::array<double, 2> error_mm{};
  std::array<double, 3> motor_deg{};    ///< the true angles
  std::array<double, 3> aim_deg{};      ///< the aim at the true pose (filled when asked for)
  std::array<double, 3> command_dps{};  ///< the velocities the engine last commanded
  control::Status status = control::Status::no_data;  ///< the stabilizer's last step
  bool counted = false;                               ///< inside the truth window
};
using TruthSink = std::function<void(const TruthRecord&)>;
/// One command line the engine wrote to the motor line ("VT 1.234\r", CR included), at t_s.
using CommandSink = std::function<void(double t_s, std::string_view line)>;

/// What the host did, as the loop saw it (the engine's byte-level outputs and its accessors).
struct HostCounters {
  std::uint64_t samples = 0;  ///< VAL samples the engine took (Engine::samples)
  std::uint64_t frames_not_taken =
      0;  ///< frames VAL sent that gave no sample (rejected, gated, missed at start)
  std::uint64_t steps = 0;  ///< samples that ran the stabilizer (stabilizing, unreachable, holding)
  std::array<std::uint64_t, 10> status_counts{};  ///< those steps by control::Status
  std::uint64_t velocities_decided = 0;  ///< axis velocities the stabilizer decided to send
  std::uint64_t command_lines = 0;       ///< command lines written to the motor line
  std::uint64_t velocity_lines = 0;      ///< of them V
  std::uint64_t position_lines = 0;      ///< of them P (read-backs)
  std::uint64_t reply_lines = 0;         ///< reply lines received
  /// The largest count of lines written and not yet answered, as the wire shows it.
  std::uint64_t max_unanswered = 0;
  double first_sample_s = -1,
         last_sample_s = -1;  ///< when the engine took its first and last sample
  double ready_s = -1;        ///< when the engine was first on target; -1: never
};

class ClosedLoop {
 public:
  /// Precondition: check(options) is empty (else std::invalid_argument with its text).
  explicit ClosedLoop(const LoopOptions& options);
  ClosedLoop(const ClosedLoop&) = delete;
  ClosedLoop& operator=(const ClosedLoop&) = delete;

  /// Runs to t_end_s; `each` is called after every event with its time.
  void run_until(double t_end_s, const std::function<void(double)>& each = {});
  /// Hands what the engine wrote to the world (and its events to events()).
  void flush(double t_s);

  /// Every truth sample from now on; `with_aim`: fill TruthRecord::aim_deg (a head aim each).
  void set_truth_sink(TruthSink sink, bool with_aim = false);
  void set_command_sink(CommandSink sink) { command_sink_ = std::move(sink); }
  /// The run's record (run_record.hpp) from now on, with the world's truth; finish_record()
  /// hands out the rows still held.
  void set_record_sink(RecordSink sink);
  void finish_record();
  /// The aim (tilt, left, right, deg) at the true pose at t_s: what would be exact.
  std::array<double, 3> true_aim_deg(double t_s) const;

  engine::Engine& engine() { return *engine_; }
  const engine::Engine& engine() const { return *engine_; }
  DeviceWorld& world() { return *world_; }
  const DeviceWorld& world() const { return *world_; }
  const LoopOptions& options() const { return options_; }
  double now() const { return t_; }
  const std::string& motor_tx() const { return motor_tx_; }
  const std::vector<engine::LogEvent>& events() const { return events_; }
  const HostCounters& host() const { return host_; }

 private:
  struct Action {
    double t_s;
    std::size_t index;  // into options_.switches
  };
  void on_truth(const TruthSample& s);
  void extend_targets();
  void apply_actions(double t_s);
  void deliver_val(double t_s);
  void note_engine(double t_s);
  double next_action_s() const;

  LoopOptions options_;
  std::unique_ptr<DeviceWorld> world_;
  std::unique_ptr<engine::Engine> engine_;
  kin::HeadModel truth_head_;
  TruthEvaluator truth_eval_;  // the record's truth
  double t_ = 0;
  bool val_closed_ = false;
  std::vector<TargetEvent> targets_;  // the scenario's, up to targets_horizon_s_
  std::size_t next_target_ = 0;
  double targets_horizon_s_ = 0;
  std::vector<Action> actions_;  // time order
  std::size_t next_action_ = 0;
  Rng jitter_rng_;
  std::deque<Delivery> val_pending_;  // read late (read_jitter_s)
  double last_val_read_s_ = 0;
  std::uint64_t samples_seen_ = 0;
  std::string motor_tx_;
  std::string motor_line_;  // a command line not yet complete
  std::vector<engine::LogEvent> events_;
  TruthSink truth_sink_;
  bool truth_with_aim_ = false;
  CommandSink command_sink_;
  HostCounters host_;
  std::unique_ptr<RunRecorder> recorder_;
};

/// The summary of a run: the world's ground truth (pooled and per camera) and the host's.
struct LoopResult {
  WorldStats world;                    ///< pooled over both cameras, and the controller's view
  std::array<ErrorStats, 2> camera{};  ///< left, right (each with its drift)
  /// Per axis: the mean of (aim at the true pose - true angle) over the last tenth of the truth
  /// window minus that over the first tenth, deg: which way each axis wanders.
  std::array<double, 3> axis_drift_deg{};
  HostCounters host;
  MotorController::Counters controller;
  engine::Phase final_phase = engine::Phase::starting;
  double mean_sample_interval_s = 0;
  double truth_from_s = 0;  ///< where the truth window began
  /// Issue 16: each axis's identified timing at the end, and its lag behind the aim (s, NaN:
  /// not determined).
  std::array<control::TimingEstimate, 3> timing{};
  std::array<double, 3> lag_behind_aim_s{};
};

/// Runs `options` for duration_s of simulated time. `sink` gets every truth sample (with the
/// aim when `sink_with_aim`), `commands` every command line, `record` the run's record.
LoopResult run_closed_loop(const LoopOptions& options, double duration_s,
                           const TruthSink& sink = {}, bool sink_with_aim = false,
                           const CommandSink& commands = {}, const RecordSink& record = {});

}  // namespace gazed::sim
