#pragma once
// The robot's side of the serial lines, at the byte level: VAL (robotalk pushed, or probocom
// answering requests) and the head's motor controller, on lines with their wire times, in the
// simulated world of a scenario, with the ground-truth gaze error taken every millisecond and
// faults injected on request. Pure and time-stepped: bytes and times in, bytes out.
//
// The same world runs behind ptys (gazesim serve, gazed's embedded simulator) and in-process
// against the daemon's Engine in tests, so that what the tests prove is what the ptys carry.
// It reuses sim/'s models (scenario, ValSensor, MotorController, TruthEvaluator) and drivers/'
// controller-side codec (the bytes PROTOCOLS.md fixes).

#include "gazed/drivers/motor_codec.hpp"
#include "gazed/drivers/probocom.hpp"
#include "gazed/kinematics/head.hpp"
#include "gazed/sim/motor_controller.hpp"
#include "gazed/sim/playback.hpp"
#include "gazed/sim/rng.hpp"
#include "gazed/sim/scenario.hpp"
#include "gazed/sim/truth.hpp"
#include "gazed/sim/val_sensor.hpp"

#include <cstdint>
#include <deque>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace gazed::sim {

/// Faults the world injects (gazesim serve flags). Rates are per second of simulated time or
/// per byte; every draw comes from the seed, so a run is reproducible.
struct FaultConfig {
  double garbage_per_s = 0;        ///< bursts of 1-40 random bytes inserted on the VAL line
  double bitflip_per_byte = 0;     ///< probability that a VAL byte has one bit flipped
  double drop_frame_prob = 0;      ///< probability that a VAL frame is not sent at all
  double truncate_frame_prob = 0;  ///< probability that a VAL frame loses its tail (and CR LF)
  /// VAL sends nothing from stall_at_s for stall_ms (a stalled controller).
  double stall_at_s = -1;
  double stall_ms = 0;
  /// The motor controller stops answering (and executing) from motor_silent_at_s for
  /// motor_silent_ms; what arrives meanwhile is lost.
  double motor_silent_at_s = -1;
  double motor_silent_ms = 0;
  /// The VAL device goes away every val_close_every_s for val_close_ms (the pty server closes
  /// and reopens it; in-process, the line is reported down and up).
  double val_close_every_s = 0;
  double val_close_ms = 0;
  int val_close_count = 0;     ///< 0: unlimited
  double val_close_at_s = -1;  ///< the first time it goes away, s (-1: at val_close_every_s)
  /// Another program writes `flood_count` velocity commands at once onto the motor line at
  /// flood_at_s (flood_controller()): with more than 8 the controller overflows (FAULT).
  double flood_at_s = -1;
  int flood_count = 0;
  /// The line the flood is written on: 0 (the shared line, or the tilt's), 1 left, 2 right.
  int flood_line = 0;
  /// Motor line `motor_close_line` (0 shared or tilt, 1 left, 2 right) is unplugged at
  /// motor_close_at_s for motor_close_ms (the pty server closes and reopens it): what is
  /// written meanwhile is lost, the controller's replies too; its axis keeps the velocity it
  /// was given (nobody can stop it).
  double motor_close_at_s = -1;
  double motor_close_ms = 0;
  int motor_close_line = 0;
  /// VAL sends valid frames of the true location at val_flood_hz (far faster than its 9600
  /// baud line could, as a pty allows) from val_flood_at_s for val_flood_ms, besides its own.
  double val_flood_at_s = -1;
  double val_flood_ms = 0;
  double val_flood_hz = 1000;
  /// Repeats (a soak, issue 15): with `*_every_s` > 0, the stall, the silence, the controller
  /// flood and the VAL flood come back once in every later period of that length after their
  /// first time, and each VAL closure after the first, at a random offset of up to
  /// `jitter_s` into the period (drawn from the seed and the period's number; FaultWindows).
  double stall_every_s = 0;
  double motor_silent_every_s = 0;
  double flood_every_s = 0;
  double val_flood_every_s = 0;
  double jitter_s = 0;
};

/// The times of a fault that lasts `ms` from `at_s` and, with every_s > 0, comes back in each
/// later period of every_s at an offset in [0, jitter_s] of its own (capped so that a window
/// stays inside its period). Stateless: window k's start is a function of k and the key.
struct FaultWindows {
  double at_s = -1;
  double ms = 0;
  double every_s = 0;
  double jitter_s = 0;
  std::uint64_t key = 0;
  /// Window k's start and end, s (k = 0: at_s).
  double start(long long k) const;
  double end(long long k) const { return start(k) + ms / 1000.0; }
  /// The window that contains t_s, or -1.
  long long window_at(double t_s) const;
};

struct DeviceWorldConfig {
  std::string scenario = "circle";
  std::uint64_t seed = 1;
  kin::HeadGeometry geometry{};
  ValSensorConfig val{};
  MotorControllerConfig motor{};
  /// One controller per axis, each on its own line (PROTOCOLS.md): own buffer, own FAULT, own
  /// axis letter only (another: E1). false: one controller for all three on one line.
  bool motor_per_axis = false;
  double motor_baud = 9600;
  double motor_bits_per_byte = 10;
  /// The motors' angles at the start (the head somewhere, not on target), deg.
  std::array<double, 3> initial_motor_deg{0, 0, 0};
  FaultConfig faults{};
  double truth_period_s = 0.001;
  /// Ground truth is accumulated only while the world says the host should be on target: from
  /// this time on (the start-up slew excluded), s.
  double truth_from_s = 0;
  /// ... until this time (a test stops the host after it), s.
  double truth_until_s = std::numeric_limits<double>::infinity();
  /// Keep every CommandChange (command_log()); off for unbounded runs.
  bool keep_command_log = false;
  /// A recorded VAL line instead of the simulated one (robotalk: pushed, nothing answers the
  /// host): its chunks at their times, its poses the arm's motion and its target the scenario's
  /// (playback.hpp; `scenario` is then not used). VAL faults are not injected into it.
  std::shared_ptr<const ValPlayback> val_playback;
};

/// A commanded velocity changing at the controller (a V executed, S, a FAULT's stop), in world
/// time: the ground truth of what reached the motors.
struct CommandChange {
  double t_s = 0;
  std::size_t axis = 0;  ///< 0 tilt, 1 left, 2 right
  double from_dps = 0, to_dps = 0;
};

/// One return of the VAL device (FaultConfig::val_close_*) and what the host did about it.
struct ValReopen {
  double t_s = 0;                   ///< when the device came back
  bool stopped_while_away = false;  ///< every commanded velocity was 0 at some moment while away
  double resumed_after_ms =
      -1;  ///< reopen to the first commanded velocity changed to non-zero; -1: never
};

/// Summary of the ground truth, as gazesim prints it.
struct WorldStats {
  double rms_deg = 0, p95_deg = 0, max_deg = 0, drift_deg = 0, mean_deg = 0;
  double rms_mm = 0, max_mm = 0;
  std::uint64_t truth_samples = 0;
  std::uint64_t val_frames = 0;
  std::uint64_t commands_received = 0;  ///< motor command lines the controller got
  std::uint64_t velocity_commands = 0;
  std::uint64_t faults = 0;  ///< commands that overflowed the buffer (each enters or renews FAULT)
  /// The same per motor line (0 the shared line or the tilt's, 1 left, 2 right).
  std::array<std::uint64_t, 3> line_faults{};
  /// The first controller flood: from it to every commanded velocity at 0 (0: at once, as a
  /// shared controller's FAULT stops all three), and from then to the first change to a
  /// non-zero velocity (the host re-aimed); -1: did not happen (or no flood).
  double flood_stop_ms = -1;
  double flood_resume_ms = -1;
  /// The motor line's unplugging: from it to every axis of the lines still plugged at 0, and
  /// from its return to the first change to a non-zero velocity; -1: did not happen.
  double motor_close_stop_ms = -1;
  double motor_close_resume_ms = -1;
  std::uint64_t motor_closures = 0;
  std::uint64_t motor_close_lost_bytes = 0;  ///< host bytes written while it was unplugged
  std::uint64_t range_errors = 0;
  std::uint64_t syntax_errors = 0;  ///< E1 answered
  std::uint64_t garbage_bursts = 0;
  std::uint64_t injected_garbage_bytes = 0, injected_bitflips = 0, dropped_frames = 0,
                truncated_frames = 0;
  std::uint64_t val_closures = 0;
  /// Windows of the repeatable faults that began (FaultConfig::*_every_s; 1 for a one-shot).
  std::uint64_t stalls = 0, motor_silences = 0, controller_floods = 0, val_floods = 0;
  /// Per stall, in order: from its start to every commanded velocity at 0 (0 if already), ms;
  /// -1: the motors were not stopped while it lasted.
  std::vector<double> stall_stops_ms;
  std::array<double, 3> max_abs_angle_deg{};
  std::array<double, 3> max_abs_velocity_dps{};

  // What the host commanded, seen at the controller (docs/testing.md "Observation").
  std::uint64_t val_bytes = 0;         ///< bytes of the frames sent (faults included)
  std::uint64_t corrupted_frames = 0;  ///< frames sent with at least one bit flipped
  std::uint64_t flood_frames = 0;      ///< extra frames of a VAL flood
  std::array<double, 3>
      final_commanded_dps{};  ///< the controller's commanded velocities now (filled by summary())
  std::array<double, 3>
      max_abs_commanded_dps{};  ///< the largest |value| of a V the host sent (E2 ones too)
  std::uint64_t non_finite_commands = 0;  ///< commands whose value decoded to a non-finite number
  /// Commands that overflowed the buffer (each one counts; `faults` counts them all): those a
  /// host command caused in a buffer holding only host commands, and the others (the flood's
  /// own beyond 8, and host commands meeting a buffer a flood filled, until it drains).
  std::uint64_t host_overflows = 0;
  std::uint64_t flood_overflows = 0;
  std::uint64_t flooded_commands = 0;
  std::uint64_t command_changes = 0;  ///< CommandChange events
  /// Stall: from stall_at_s to every commanded velocity 0 (0 if already), and from the stall's
  /// end to the first change to a non-zero velocity; -1: did not happen (or no stall).
  double stall_stop_ms = -1;
  double stall_resume_ms = -1;
  /// Silent controller: bytes lost while it did not listen, and from the end of the silence to
  /// the first change to a non-zero velocity.
  std::uint64_t silent_lost_bytes = 0;
  double silent_resume_ms = -1;
  std::vector<ValReopen> val_reopens;
};

/// One ground-truth sample (every DeviceWorldConfig::truth_period_s), for a time series.
struct TruthSample {
  double t_s = 0;
  std::array<double, 2> error_deg{};  ///< left, right camera
  std::array<double, 2> error_mm{};   ///< the target's distance from each optic axis
  std::array<double, 3> motor_deg{};  ///< the true angles, tilt, left, right
  bool counted = false;               ///< inside the truth window (in the statistics)
};
using TruthObserver = std::function<void(const TruthSample&)>;

/// Chunks the devices put on the lines, with the time their last byte reaches the host.
struct Delivery {
  double t_s = 0;
  std::string bytes;
};

inline constexpr double kNeverS = std::numeric_limits<double>::infinity();

class DeviceWorld {
 public:
  /// `config.scenario` must be a known scenario name (scenario_names()).
  DeviceWorld(const DeviceWorldConfig& config, double t0_s = 0);

  /// Bytes the host wrote to the VAL line at t_s (probocom requests; ignored by robotalk).
  void host_to_val(double t_s, std::string_view bytes);
  /// Bytes the host wrote to motor line `line` (0 .. motor_lines() - 1: the shared line, or
  /// tilt, left, right) at t_s. They cross the line at its baud rate (behind whatever is still
  /// on the wire) and reach the controller's decoder byte by byte.
  void host_to_motor(std::size_t line, double t_s, std::string_view bytes);
  void host_to_motor(double t_s, std::string_view bytes) { host_to_motor(0, t_s, bytes); }
  /// 1 (a shared controller) or 3 (one per axis: tilt, left, right).
  std::size_t motor_lines() const { return lines_.size(); }
  /// The motor line that carries an axis.
  std::size_t line_of(drivers::Axis axis) const {
    return lines_.size() == 1 ? 0 : drivers::axis_index(axis);
  }
  /// Motor line `line` is unplugged now (FaultConfig::motor_close_*).
  bool motor_closed(std::size_t line) const;

  /// A burst of `n` velocity commands reaching the controller at once at t_s (another program
  /// writing on the line at a higher rate, or a host that does not count its commands): with
  /// n > 8 the buffer overflows and the controller enters FAULT (PROTOCOLS.md).
  void flood_controller(double t_s, int n, std::size_t line = 0);

  /// Moves the world to t_s: VAL frames, controller ticks and replies, truth samples, faults.
  void advance(double t_s);
  /// The next time advance() has something to do.
  double next_event_s() const;
  /// The next time advance() puts bytes on a line or changes what the host can see (truth
  /// samples excluded: they may be taken late, by a later advance(), with the same result).
  double next_output_s() const;

  /// What reached the host by the last advance() (taken).
  std::vector<Delivery> take_val();
  std::vector<Delivery> take_motor(std::size_t line);
  std::vector<Delivery> take_motor() { return take_motor(0); }

  /// The VAL device is away now (FaultConfig::val_close_*): the pty server closes the device.
  bool val_closed() const { return val_closed_; }

  const WorldStats& stats() const { return stats_; }
  /// Finishes the statistics (p95, drift) from what was accumulated.
  WorldStats summary() const;
  /// The same ground truth for one camera (0 left, 1 right).
  ErrorStats camera_summary(std::size_t side) const { return errors_.stats(side); }
  /// Room for this many counted truth samples (a run of known length).
  void reserve_truth(std::size_t samples) { errors_.reserve(samples); }
  /// The controller of motor line `line` (a per-axis one drives only its own axis).
  const MotorController& controller(std::size_t line = 0) const { return lines_[line].controller; }
  /// An axis's true angle, velocity and commanded velocity, from the controller driving it.
  double motor_angle_deg(drivers::Axis a) const { return controller(line_of(a)).angle_deg(a); }
  double motor_velocity_dps(drivers::Axis a) const {
    return controller(line_of(a)).velocity_dps(a);
  }
  double commanded_dps(drivers::Axis a) const { return controller(line_of(a)).commanded_dps(a); }
  /// The true pose of TOOL as a VAL location, and the current target.
  const Scenario& scenario() const { return *scenario_; }
  kin::Loc true_loc(double t_s) const;
  kin::Vec3 target(double t_s) const { return scenario_->target(t_s).position_lab; }
  double time_s() const { return t_; }
  /// The last truth sample: gaze error of each camera, deg.
  std::array<double, 2> last_error_deg() const { return last_error_deg_; }
  /// Every change of a commanded velocity at the controller (with keep_command_log).
  const std::vector<CommandChange>& command_log() const { return command_log_; }
  /// Called with every truth sample as advance() takes it (empty: none).
  void set_truth_observer(TruthObserver observer) { truth_observer_ = std::move(observer); }
  /// Moves the start of the truth window (DeviceWorldConfig::truth_from_s) to t_s: samples
  /// from then on are counted (a host that says when it is on target).
  void count_truth_from(double t_s) { config_.truth_from_s = t_s; }
  double truth_from_s() const { return config_.truth_from_s; }

 private:
  /// One motor controller and its line (the shared one, or one per axis).
  struct MotorLine {
    MotorController controller;
    drivers::MotorCommandDecoder decoder;
    std::deque<std::pair<double, char>> in;  // host -> controller bytes: (arrival, byte)
    double in_free_s = 0;                    // when the host->controller wire is free
    double out_free_s = 0;                   // when the controller->host wire is free
    std::vector<Delivery> out;
    std::vector<TimedReply> replies;
    bool flood_in_queue = false;  // commands of a flood_controller() still in the buffer
  };
  void emit_val(const ValFrame& frame);
  void inject_garbage(double t_s);
  void motor_byte_arrives(MotorLine& line, char byte, double t_s);
  void deliver_replies(MotorLine& line);
  void deliver_all_replies();
  void count_faults();
  /// The next motor event: a byte arriving or a controller tick, and its line.
  std::pair<double, std::size_t> next_motor_byte() const;
  std::pair<double, std::size_t> next_motor_tick() const;
  double next_motor_close_edge_s() const;
  void truth_at(double t_s);
  bool motor_silent(double t_s) const;
  double val_next_close_s() const;
  double next_flood_s() const;
  void emit_flood_frame(double t_s);
  void flood_now(MotorLine& line, double t_s, int n);
  /// Compares the controller's commanded velocities with the last seen ones after an event.
  void observe_commands(double t_s);
  /// Counts the windows of the repeatable faults as they begin (observe_commands).
  void observe_windows(double t_s, bool all_zero);

  DeviceWorldConfig config_;
  std::unique_ptr<Scenario> scenario_;
  kin::HeadModel head_;
  TruthEvaluator truth_;
  ValSensor sensor_;
  std::vector<MotorLine> lines_;
  drivers::ProbocomRequestDecoder request_decoder_;
  Rng fault_rng_;
  double t_ = 0;

  std::vector<Delivery> val_out_;

  // probocom: requests whose last byte has reached VAL, waiting for VAL's answer.
  std::deque<ValFrame> probocom_answers_;
  double next_garbage_s_ = 0;
  double next_truth_s_ = 0;
  std::size_t next_playback_ = 0;  // the next chunk of config_.val_playback
  double next_val_s() const;
  bool val_closed_ = false;
  double val_close_until_s_ = 0;
  int val_closes_done_ = 0;
  FaultWindows stall_, silence_, flood_, val_flood_, val_close_, motor_close_;
  long long floods_done_ = 0;
  bool motor_was_closed_ = false;  // observe_commands: the last state of the unplugged line
  bool flood_stopped_ = false;     // every commanded velocity reached 0 after the flood
  long long val_flood_window_ = 0;
  std::uint64_t val_flood_sent_ = 0;  // frames of the current VAL flood window
  double next_val_flood_s_ = kNeverS;
  long long stall_window_ = -1, silence_window_ = -1;  // the last window observed

  // Observation (observe_commands).
  std::array<double, 3> seen_dps_{};
  std::vector<CommandChange> command_log_;
  bool stall_stopped_ = false;
  bool val_all_zero_while_away_ = false;

  WorldStats stats_;
  ErrorAccumulator errors_;  // every counted truth sample, both cameras in turn
  std::array<double, 2> last_error_deg_{};
  TruthObserver truth_observer_;
};

}  // namespace gazed::sim
