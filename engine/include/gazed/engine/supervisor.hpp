#pragma once
// The supervisor: the engine's phases and fail-safes (docs/daemon.md "Phases" and
// "Fail-safes"). It decides when the stabilizer's commands may reach the motors: the start-up
// slew onto the target (aiming), the VAL watchdog (no-data), an unreachable target, a motor
// FAULT or a silent controller (S, then re-aim), a lost line, hold and jog, and the shutdown
// (S, then stopped). It also keeps the motors as the engine knows them: the velocities last
// commanded, the read-back angles and the calibration offsets.

#include "gazed/config/config.hpp"
#include "gazed/control/sample_gate.hpp"
#include "gazed/control/stabilizer.hpp"
#include "gazed/drivers/motor_link.hpp"
#include "gazed/engine/events.hpp"
#include "gazed/engine/ports.hpp"
#include "gazed/kinematics/axis.hpp"
#include "gazed/kinematics/head.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace gazed::engine {

enum class Phase : std::uint8_t {
  starting,     ///< waiting for the first valid sample and the motors' first answer
  aiming,       ///< slewing the cameras onto the target with A
  stabilizing,  ///< the stabilizer's commands go to the motors
  holding,      ///< hold (or jog): the motors are stopped until resume
  no_data,      ///< no valid sample for watchdog.stream_timeout_ms: motors stopped
  unreachable,  ///< the target cannot be aimed at from here: motors stopped until it can
  motor_fault,  ///< the controller reported FAULT (or its line was lost): S, then re-aim
  stopping,     ///< shutting down: S sent, waiting for its K
  stopped,      ///< shut down
  failed,       ///< cannot start (the start-up target is unreachable): the process exits 1
};
const char* to_string(Phase p);

/// One axis's slew of a jog or parallel: where it was asked to go, and where it stops (the
/// link's limit and the wire's 0.001 deg applied).
struct Slew {
  kin::Axis axis = kin::Axis::tilt;
  double requested_deg = 0;
  double to_deg = 0;
  bool clamped = false;  ///< requested_deg was beyond the axis limit: to_deg is the limit
};

/// "val", "motor" (shared line) or "motor.T", "motor.L", "motor.R" (a line per axis, as in
/// captures).
std::string port_name(const drivers::MotorLinks& links, Port port);

class Supervisor {
 public:
  /// The parts the supervisor acts on: the Engine's, which outlive it.
  struct Parts {
    const config::Config& config;  ///< the running configuration (a reload swaps it in place)
    const kin::HeadModel& head;
    const control::SampleGate& gate;  ///< the last accepted sample: where the head is
    control::Stabilizer& stabilizer;
    drivers::MotorLinks& links;
    EventLog& log;
  };
  Supervisor(const Parts& parts, const std::array<double, 3>& calibration_offsets_deg);

  /// The engine cannot start (a configuration its parts refuse): failed, with `why`.
  void fail_at_start(std::string why);

  Phase phase() const { return phase_; }
  const std::string& phase_reason() const { return phase_reason_; }
  /// True once stabilization has started the first time.
  bool ready() const { return ready_; }
  bool finished() const { return phase_ == Phase::stopped || phase_ == Phase::failed; }
  const std::string& fatal_error() const { return fatal_error_; }
  bool line_up(Port port) const { return port < kMaxPorts && line_up_[port]; }

  // --- Events ----------------------------------------------------------------------------------
  void on_line_up(Port port, double t_s);
  void on_line_down(Port port, double t_s, const std::string& why);
  /// A sample passed the gate at t_now_s: whether the stabilizer steps on it (in the phases
  /// that command the motors, or hold them), or only the last pose is updated.
  bool on_sample(double t_now_s);
  /// The stabilizer's step on that sample: an unreachable target, or a reachable one again.
  void after_step(const control::StepResult& result, double t_now_s);
  /// A reply of a motor link: read-backs, refused commands.
  void on_motor_report(const drivers::MotorLinkReport& report);
  /// After the motor replies of one read: faults, silence, a slew done, a stop answered.
  void after_motor_bytes(double t_s);
  /// Time passes: the VAL watchdog, the slew's deadline, the stop's deadline, the links.
  /// False when the shutdown's deadline ended it (S not answered in time): nothing more goes
  /// out.
  bool on_tick(double t_s);
  /// SIGTERM/SIGINT: S on every motor line, then stopped once each is answered (bounded).
  /// True when S is to go out (false: already stopping or stopped, or no motor line to stop).
  bool request_shutdown(double t_s);
  /// The next time on_tick() has something to do for the supervisor.
  double next_deadline_s() const;

  // --- The operator's requests (the engine's commands) ----------------------------------------
  /// Stops the motors and holds them until resume().
  void hold(double t_s);
  /// Re-aims at the target and stabilizes; false (nothing done) when not holding.
  bool resume(double t_s);
  /// A new target: re-aims when stabilizing or unreachable, and when holding if
  /// `releases_hold` (the operator's target command does; a reloaded target does not).
  void retarget(double t_s, bool releases_hold);
  /// Holds (stopping the motors unless already holding) and slews one axis: by `deg` from
  /// where it is going (the last jog's destination while holding, else its present angle), or
  /// to `deg` when `absolute`. The slew, or nullopt (nothing done) for a relative jog while the
  /// axis angle is not known.
  std::optional<Slew> jog(kin::Axis axis, double deg, bool absolute, double t_s);
  /// Holds as jog() does and slews every axis to its kinematic zero (the calibration
  /// offsets): the pans parallel, the tilt level (TR394 6.2's "ex parallel").
  std::vector<Slew> parallel(double t_s);
  /// What zero would make the calibration offsets: the present motor angles, or nullopt while
  /// an axis angle is not known.
  std::optional<std::array<double, 3>> zero_offsets(double t_s) const;
  /// New calibration offsets (zero's, once saved) from now on.
  void set_calibration(const std::array<double, 3>& offsets_deg);

  // --- The motors as the engine knows them ----------------------------------------------------
  /// The motor angles (read back, else the dead-reckoned model), deg; NaN while unknown.
  std::array<double, 3> present_motor_deg(double t_s) const;
  const std::array<double, 3>& calibration_offsets_deg() const { return offsets_deg_; }
  /// The velocity last commanded to each axis (0 after a stop or a slew), deg/s.
  const std::array<double, 3>& commanded_dps() const { return commanded_dps_; }
  /// The engine handed the links a velocity for an axis.
  void commanded(kin::Axis axis, double dps) { commanded_dps_[kin::axis_index(axis)] = dps; }
  std::uint64_t motor_faults() const { return motor_faults_; }
  std::uint64_t aims() const { return aims_; }

 private:
  /// Every motor line is up.
  bool motors_up() const;
  void enter(Phase p, const std::string& reason);
  void begin_aim(double t_s, bool at_start);
  void check_aim_done(double t_s);
  void check_links(double t_s);
  void stop_motors(double t_s);
  /// S on every line (and the model stopped) after a fault: re-aim once answered.
  void stop_for_fault(double t_s, double deadline_s);

  Parts parts_;
  Phase phase_ = Phase::starting;
  std::string phase_reason_;
  bool ready_ = false;
  std::string fatal_error_;
  std::array<bool, kMaxPorts> line_up_{};
  double last_valid_s_ = 0;  ///< the last sample the gate accepted arrived then (the watchdog)
  std::uint64_t motor_faults_ = 0;
  std::uint64_t aims_ = 0;

  // Aiming: slew targets (motor frame, deg), when the slew started, and its deadline.
  std::array<double, 3> aim_deg_{};
  double aim_started_s_ = 0;
  double aim_deadline_s_ = 0;
  double stop_deadline_s_ = 0;
  bool resume_after_stop_ = false;

  /// Holds for jog() and parallel(): S and the holding phase unless already holding.
  void hold_for_slews(double t_s, const std::string& why);
  Slew slew_axis(kin::Axis axis, double requested_deg);

  std::array<double, 3> offsets_deg_{};
  /// Where each axis was last slewed by jog() or parallel() while holding (a relative jog
  /// goes on from there); cleared by S and on leaving the holding phase.
  std::array<std::optional<double>, 3> jog_goal_deg_{};
  std::array<double, 3> readback_deg_{};
  std::array<double, 3> readback_s_{-1, -1, -1};
  double first_sample_s_ = -1;  ///< the first sample while starting (the read-back wait)
  std::array<double, 3> commanded_dps_{};
};

}  // namespace gazed::engine
