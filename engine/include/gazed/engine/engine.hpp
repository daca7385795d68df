#pragma once
// The daemon's logic as a deterministic state machine: bytes and times in, bytes out. The Asio
// shell (daemon/app.hpp) feeds it what the lines read and writes what it returns; a replay on a
// virtual clock (gazereplay) and the tests feed it the same way, so every run of the same
// inputs gives the same bytes out. docs/architecture.md names the parts it orchestrates;
// docs/daemon.md describes the phases and the fail-safes.
//
// One sample's path (ARCHITECTURE.md), in on_val_bytes():
//   VAL bytes -> ValIngest (codec, stamp, P frames through the arm's FK)
//     -> control::SampleGate -> Supervisor::on_sample (does this phase step?)
//     -> Stabilizer::step -> per-axis velocities -> MotorLinks (newest per axis, window)
//     -> motor codec -> bytes for the motor port(s)

#include "gazed/config/config.hpp"
#include "gazed/control/sample_gate.hpp"
#include "gazed/control/stabilizer.hpp"
#include "gazed/drivers/motor_link.hpp"
#include "gazed/engine/commands.hpp"
#include "gazed/engine/events.hpp"
#include "gazed/engine/latency.hpp"
#include "gazed/engine/observer.hpp"
#include "gazed/engine/ports.hpp"
#include "gazed/engine/status.hpp"
#include "gazed/engine/supervisor.hpp"
#include "gazed/engine/val_ingest.hpp"
#include "gazed/kinematics/head.hpp"

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace gazed::engine {

/// Keeps the offsets `zero` measured (the shell: config::save_calibration to
/// calibration.path): nullopt once kept, else why not (the offsets then do not apply).
using CalibrationSaver =
    std::function<std::optional<std::string>(const std::array<double, 3>& offsets_deg)>;

/// Everything the engine is built from; the shell resolves files (head profile, calibration).
struct EngineSetup {
  config::Config config;
  kin::HeadGeometry geometry;
  /// Motor angle minus kinematic angle, per axis (tilt, left, right), deg (`gazectl zero`).
  std::array<double, 3> calibration_offsets_deg{};
  /// Called by `zero` before the new offsets apply; empty: they apply unsaved (a replay).
  CalibrationSaver save_calibration = {};
};

class Engine {
 public:
  /// `setup.config` must have passed the loader's validation. `t_s`: the start, monotonic.
  Engine(const EngineSetup& setup, double t_s);
  Engine(const Engine&) = delete;  // its parts refer to each other
  Engine& operator=(const Engine&) = delete;

  // --- Inputs ----------------------------------------------------------------------------------
  /// Bytes read from VAL at t_s (the read's completion stamp).
  void on_val_bytes(double t_s, std::string_view bytes);
  /// Bytes read from motor line `port` (1..motor_ports()) at t_s.
  void on_motor_bytes(Port port, double t_s, std::string_view bytes);
  /// A line opened (also after a loss) or was lost.
  void on_line_up(Port port, double t_s);
  void on_line_down(Port port, double t_s, const std::string& why);
  /// Bytes the shell wrote to `port` completed at t_s (the latency figure).
  void on_written(Port port, double t_s);
  /// Time passes: call at next_deadline_s() at the latest.
  void on_tick(double t_s);
  /// An operator's request (commands.hpp). reload and watch are the shell's.
  Reply command(const Command& command, double t_s);
  /// Swaps in a validated configuration whose changes config::check_reload accepted, at this
  /// sample boundary: every changed field is applied to the parts it retunes (the config
  /// binding's ReloadPlan: the stabilizer bumplessly, the motor links' read-back period and
  /// limits, the poller's rate, the target; the supervisor reads its fields where it uses
  /// them), and their dotted paths are returned in table order. A non-reloadable change, or a
  /// setting a part refuses, applies nothing (an error event says why) and returns an empty
  /// list.
  std::vector<std::string> reload(const config::Config& next, double t_s);
  /// SIGTERM/SIGINT: S on every motor line, then stopped once each is answered (bounded).
  void request_shutdown(double t_s);
  /// The record hook (observer.hpp): `observer` is told every VAL frame (nullptr: none). It
  /// must outlive the engine or be removed first.
  void set_observer(Observer* observer) { observer_ = observer; }

  // --- Outputs ---------------------------------------------------------------------------------
  /// Bytes to write, in order (taken: the engine forgets them).
  std::vector<Write> take_writes();
  std::vector<LogEvent> take_events() { return log_.take(); }
  /// The next time on_tick() has something to do.
  double next_deadline_s() const;

  Phase phase() const { return supervisor_.phase(); }
  /// True once stabilization has started the first time (the shell then tells systemd READY).
  bool ready() const { return supervisor_.ready(); }
  bool finished() const { return supervisor_.finished(); }
  const std::string& fatal_error() const { return supervisor_.fatal_error(); }

  Status status(double t_s) const;
  std::size_t motor_ports() const { return links_.line_count(); }
  /// "val", "motor" (shared line) or "motor.T", "motor.L", "motor.R" (a line per axis, as in
  /// captures).
  std::string port_name(Port port) const { return engine::port_name(links_, port); }
  const config::Config& config() const { return config_; }
  const control::Stabilizer& stabilizer() const { return stabilizer_; }
  /// Samples the gate accepted.
  std::uint64_t samples() const { return gate_.accepted(); }
  const std::array<double, 3>& commanded_dps() const { return supervisor_.commanded_dps(); }

 private:
  void handle_frame(const ValFrame& frame, double t_now_s);
  void observe(const ValFrame& frame, double t_now_s, FrameObservation::Fate fate,
               control::SampleGate::Verdict verdict, const control::StepResult* step);
  void apply(const control::StepResult& result, double t_sample_s);
  void pump(double t_s);
  /// After line `line` was polled: the queued commands it let out (the motor wait).
  void note_released(std::size_t line, double t_s);
  Reply run(const StatusQuery&, double t_s);
  Reply run(const SetTarget& c, double t_s);
  Reply run(const SetMode& c, double t_s);
  Reply run(const Hold&, double t_s);
  Reply run(const Resume&, double t_s);
  Reply run(const Jog& c, double t_s);
  Reply run(const Parallel&, double t_s);
  Reply run(const Zero&, double t_s);
  Reply run(const Observe& c, double t_s);  // observations.cpp
  /// A tracked target: the stabilizer's target from the tracker's estimate at t_s.
  void track_target(double t_s);
  TrackerStatus tracker_status(double t_s) const;

  config::Config config_;
  kin::HeadModel head_;
  control::Stabilizer stabilizer_;
  drivers::MotorLinks links_;
  ValIngest ingest_;
  control::SampleGate gate_;
  EventLog log_;
  Supervisor supervisor_;  ///< after the parts it acts on
  CalibrationSaver save_calibration_;

  drivers::ValSample::Kind last_kind_ = drivers::ValSample::Kind::compound;
  std::uint64_t samples_ignored_ = 0;
  /// The oldest sample whose commands a line's write has not completed, per port.
  std::array<std::optional<double>, kMaxPorts> latency_pending_s_{};
  /// The sample whose velocity waits in its link, per axis (the motor wait).
  std::array<std::optional<double>, 3> queued_sample_s_{};
  /// Each line's count of motions dropped by a stop, as last seen.
  std::array<std::uint64_t, 3> discards_seen_{};
  LatencyHistogram latency_;
  LatencyHistogram motor_wait_;
  std::vector<Write> writes_;
  Observer* observer_ = nullptr;
  control::TargetTracker tracker_;
  std::optional<double> last_gap_mm_;
  bool stale_logged_ = false;
};

}  // namespace gazed::engine
