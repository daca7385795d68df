#pragma once
// The daemon's logic as a deterministic state machine: bytes and times in,
// bytes out. The Asio shell (app.hpp) feeds it what the lines read and writes
// what it returns; a replay on a virtual clock (gazereplay) and the tests feed
// it the same way, so every run of the same inputs gives the same bytes out.
// docs/daemon.md describes the phases and the fail-safes.
//
// One sample's path (ARCHITECTURE.md), in on_val_bytes():
//   VAL bytes -> robotalk/probocom codec -> stamped location (P frames: Puma
//   FK)
//     -> Stabilizer::step -> per-axis velocities -> MotorLinks (newest per
//     axis, window)
//     -> motor codec -> bytes for the motor port(s)

#include "gazed/config/config.hpp"
#include "gazed/control/stabilizer.hpp"
#include "gazed/drivers/motor_link.hpp"
#include "gazed/drivers/probocom.hpp"
#include "gazed/drivers/robotalk.hpp"
#include "gazed/engine/config_binding.hpp"
#include "gazed/engine/latency.hpp"
#include "gazed/kinematics/head.hpp"
#include "gazed/kinematics/puma.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace gazed::engine {

/// The engine's lines: 0 is VAL, 1..3 the motor controller line(s).
using Port = std::size_t;
inline constexpr Port kValPort = 0;
inline constexpr Port kMaxPorts = 4;

enum class Phase : std::uint8_t {
  starting,     ///< waiting for the first valid sample and the motors' first answer
  aiming,       ///< slewing the cameras onto the target with A
  stabilizing,  ///< the stabilizer's commands go to the motors
  holding,      ///< hold (or jog): the motors are stopped until resume
  no_data,      ///< no valid sample for watchdog.stream_timeout_ms: motors stopped
  unreachable,  ///< the target cannot be aimed at from here: motors stopped
                ///< until it can
  motor_fault,  ///< the controller reported FAULT (or its line was lost): S,
                ///< then re-aim
  stopping,     ///< shutting down: S sent, waiting for its K
  stopped,      ///< shut down
  failed,       ///< cannot start (the start-up target is unreachable): the process
                ///< exits 1
};
const char* to_string(Phase p);

struct LogEvent {
  enum class Level : std::uint8_t { debug, info, warn, error };
  Level level = Level::info;
  std::string message;
};

struct Write {
  Port port = kValPort;
  std::string bytes;
};

/// Everything the engine is built from; the shell resolves files (head profile,
/// calibration).
struct EngineSetup {
  config::Config config;
  kin::HeadGeometry geometry;
  /// Motor angle minus kinematic angle, per axis (tilt, left, right), deg
  /// (`gazectl zero`).
  std::array<double, 3> calibration_offsets_deg{};
};

/// The plausibility gate on VAL samples (docs/daemon.md "Line noise"): a frame
/// that passed the codec's checks but moved the arm faster than this since the
/// previous sample is refused, up to kImplausibleRun times in a row (then the
/// arm really is elsewhere and the sample is taken). A digit flipped by line
/// noise in the tens or hundreds of a coordinate is caught; the arm of TR394's
/// experiments moves at about 100 mm/s and a Puma at most about 1 m/s.
inline constexpr double kMaxArmSpeedMmS = 1000.0;
inline constexpr double kMaxArmRateDegS = 180.0;
inline constexpr double kGateSlackMm = 2.0;
inline constexpr double kGateSlackDeg = 0.5;
inline constexpr int kImplausibleRun = 3;
/// Whether going from `a` (at t_a) to `b` (at t_b) is beyond the gate above.
bool implausible_motion(const kin::Loc& a, double t_a, const kin::Loc& b, double t_b);

/// The second gate (docs/daemon.md "Line noise"): the arm cannot change its
/// velocity faster than these. A digit flipped in the units of an angle (`T
/// 0.0` -> `T 4.0`) keeps the frame valid and slower than kMaxArmRateDegS, but
/// it is a jump of the angular velocity no arm makes in one sample interval.
/// The new sample is compared with the straight-line extrapolation of the two
/// accepted samples before it; the residual allowed is the one a constant
/// acceleration at the limit leaves, a (t2 - t1)(t2 - t0) / 2, plus the slack
/// of VAL's one decimal (each of the three samples off by up to 0.05). The
/// limits are twice the fastest reversal of the simulator's scenarios (sweep-y:
/// 1000 mm/s reversed in 0.2 s, 10 m/s^2; sweep-o: 5.73 deg/s in 0.2 s, 57
/// deg/s^2) and above what the lab's Puma does carrying the head; a real,
/// faster move is refused at most kImplausibleRun - 1 times.
inline constexpr double kMaxArmAccelMmS2 = 20000.0;
inline constexpr double kMaxArmAngularAccelDegS2 = 360.0;
inline constexpr double kAccelSlackMm = 0.5;
inline constexpr double kAccelSlackDeg = 0.3;
/// How far a host stamp may be off the frame's true time (a busy host reads
/// late; found by bench_latency at 100 Hz): each of the three stamps off by
/// this moves the extrapolation by the speed times it, (2 + 2 dt2/dt1) times in
/// all.
inline constexpr double kStampJitterS = 0.005;
/// Whether `b` at t2 departs from the extrapolation of `a0` (t0) and `a1` (t1)
/// by more than the acceleration limits allow. False when the times are not
/// increasing.
bool implausible_acceleration(const kin::Loc& a0, double t0, const kin::Loc& a1, double t1,
                              const kin::Loc& b, double t2);

class Engine {
 public:
  /// `setup.config` must have passed the loader's validation. `t_s`: the start,
  /// monotonic.
  Engine(const EngineSetup& setup, double t_s);

  // --- Inputs
  // -------------------------------------------------------------------------------
  /// Bytes read from VAL at t_s (the read's completion stamp).
  void on_val_bytes(double t_s, std::string_view bytes);
  /// Bytes read from motor line `port` (1..motor_ports()) at t_s.
  void on_motor_bytes(Port port, double t_s, std::string_view bytes);
  /// A line opened (also after a loss) or was lost.
  void on_line_up(Port port, double t_s);
  void on_line_down(Port port, double t_s, const std::string& why);
  /// Bytes the shell wrote to `port` completed at t_s (for the latency figure).
  void on_written(Port port, double t_s);
  /// Time passes: call at next_deadline_s() at the latest.
  void on_tick(double t_s);
  /// A control-socket request (status, target, mode, hold, resume, jog, zero).
  /// reload and watch are the shell's.
  nlohmann::json command(const nlohmann::json& request, double t_s);
  /// Swaps in a validated configuration whose changes config::check_reload
  /// accepted, at this sample boundary: every changed field is applied (the
  /// stabilizer bumplessly, the motor links' read-back period and limits, the
  /// poller's rate, the watchdog), and their dotted paths are returned in table
  /// order. A non-reloadable change, or a setting a component refuses, applies
  /// nothing (an error event says why) and returns an empty list.
  std::vector<std::string> reload(const config::Config& next, double t_s);
  /// SIGTERM/SIGINT: S on every motor line, then stopped once each is answered
  /// (bounded).
  void request_shutdown(double t_s);

  // --- Outputs
  // ------------------------------------------------------------------------------
  /// Bytes to write, in order (taken: the engine forgets them).
  std::vector<Write> take_writes();
  std::vector<LogEvent> take_events();
  /// The next time on_tick() has something to do.
  double next_deadline_s() const;

  Phase phase() const { return phase_; }
  /// True once stabilization has started the first time (the shell then tells
  /// systemd READY).
  bool ready() const { return ready_; }
  bool finished() const { return phase_ == Phase::stopped || phase_ == Phase::failed; }
  const std::string& fatal_error() const { return fatal_error_; }
  /// Calibration changed by `zero` since the last call (the shell saves it).
  std::optional<std::array<double, 3>> take_calibration_change();

  nlohmann::json status(double t_s) const;
  std::size_t motor_ports() const { return links_.line_count(); }
  /// "val", "motor" (shared line) or "motor-T", "motor-L", "motor-R" (a line
  /// per axis).
  std::string port_name(Port port) const;
  const config::Config& config() const { return config_; }
  const control::Stabilizer& stabilizer() const { return stabilizer_; }
  const LatencyHistogram& latency() const { return latency_; }
  std::uint64_t samples() const { return samples_; }
  const std::array<double, 3>& commanded_dps() const { return commanded_dps_; }

 private:
  struct LastSample {
    double t_s = 0;
    kin::Loc loc;
    drivers::ValSample raw;
  };

  /// The target (and its velocity) of a configuration, from t_s on.
  void set_target(const config::StabilizationConfig& st, double t_s);
  void handle_sample(const drivers::ValSample& raw, double t_stamp_s, double age_s, double t_now_s);
  void step_stabilizer(const control::PoseSample& sample, double t_now_s);
  void apply(const control::StepResult& result, double t_now_s);
  void handle_motor_report(const drivers::MotorLinkReport& report);
  void check_links(double t_s);
  void begin_aim(double t_s, bool at_start);
  void check_aim_done(double t_s);
  void stop_motors(double t_s);
  void enter(Phase p, const std::string& reason, double t_s);
  void pump(double t_s);
  void log(LogEvent::Level level, std::string message);
  bool motors_up() const;
  double command_wire_s() const;
  drivers::MotorLink make_link(std::size_t line) const;
  std::optional<kin::Loc> to_loc(const drivers::ValSample& raw) const;
  /// The motor angles as the engine knows them (read back, else the
  /// dead-reckoned model), deg.
  std::array<double, 3> present_motor_deg(double t_s) const;

  config::Config config_;
  kin::HeadGeometry geometry_;
  kin::HeadModel head_;
  kin::PumaModel puma_;
  control::Stabilizer stabilizer_;
  drivers::MotorLinks links_;
  std::optional<drivers::RobotalkDecoder> robotalk_;
  std::optional<drivers::ProbocomPoller> poller_;

  Phase phase_ = Phase::starting;
  std::string phase_reason_;
  bool ready_ = false;
  std::string fatal_error_;
  std::string last_error_;
  std::array<bool, kMaxPorts> line_up_{};
  std::array<double, 3> offsets_deg_{};
  std::optional<std::array<double, 3>> calibration_change_;
  kin::Vec3 target_lab_ = kin::Vec3::Zero();
  kin::Vec3 target_velocity_ = kin::Vec3::Zero();
  double target_t_s_ = 0;

  std::optional<LastSample> last_sample_;
  /// The accepted sample before last_sample_ (the acceleration gate's second
  /// point); empty after a restart gap or a sample taken because the gate
  /// refused kImplausibleRun in a row.
  std::optional<LastSample> previous_sample_;
  double last_valid_s_ = 0;
  std::uint64_t samples_ = 0;
  std::uint64_t samples_ignored_ = 0;
  std::uint64_t implausible_ = 0;  ///< samples refused by the plausibility gate (speed)
  std::uint64_t implausible_acceleration_ = 0;  ///< samples refused by the acceleration gate
  int consecutive_implausible_ = 0;
  std::uint64_t motor_faults_ = 0;
  std::uint64_t aims_ = 0;
  std::uint64_t reloads_ = 0;

  // Aiming: slew targets (motor frame, deg), when the slew started, and its
  // deadline.
  std::array<double, 3> aim_deg_{};
  double aim_started_s_ = 0;
  double aim_deadline_s_ = 0;
  bool aim_at_start_ = false;
  std::array<double, 3> readback_deg_{};
  std::array<double, 3> readback_s_{-1, -1, -1};
  double stop_deadline_s_ = 0;
  bool resume_after_stop_ = false;

  std::array<double, 3> commanded_dps_{};
  std::array<std::optional<double>, kMaxPorts> latency_pending_s_{};
  LatencyHistogram latency_;

  std::vector<Write> writes_;
  std::vector<LogEvent> events_;
};

}  // namespace gazed::engine
