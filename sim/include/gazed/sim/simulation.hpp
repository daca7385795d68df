#pragma once
// The closed loop: the simulated world (scenario, VAL line, motor controller) and a simulated
// host that does what the daemon does with them: stamps each VAL frame on its arrival, runs
// the stabilizer, queues its commands on the motor line (newest velocity per axis replacing an
// unsent older one, never more unanswered commands than the controller's buffer), reads angles
// back, and answers a FAULT with S. The stabilizer sees only what the daemon would: stamped
// samples after their wire delay, and the controller's replies after theirs. The ground truth
// is taken every millisecond.
//
// Event driven and deterministic: the same configuration (and seed) gives the same result bit
// for bit. No I/O: results are values; a time series goes to a callback.

#include "gazed/control/stabilizer.hpp"
#include "gazed/sim/motor_controller.hpp"
#include "gazed/sim/scenario.hpp"
#include "gazed/sim/val_sensor.hpp"

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace gazed::sim {

struct MethodSwitch {
  double t_s = 0;
  control::Method method = control::Method::predictive;
};

struct SimConfig {
  std::string scenario = "circle";
  control::Method method = control::Method::predictive;
  double duration_s = 60.0;
  std::uint64_t seed = 1;
  kin::HeadGeometry geometry{};

  // --- Sensing (VAL line) and the host's stamping
  ValSensorConfig val{};
  /// The host stamps a frame late by a uniform [0, jitter] (scheduling), s.
  double stamp_jitter_s = 0.0;
  /// Host time from a frame's stamp to its stabilizer step (the measured processing), s.
  double processing_s = 0.0002;

  // --- Motor line and controller
  MotorControllerConfig motor{};
  /// Ticks of the controller at a phase drawn from the seed (else motor.phase_s).
  bool random_motor_phase = true;
  double motor_baud = 9600;
  double motor_bits_per_byte = 10;
  /// A P read-back after every n-th sample's commands, axes in turn; 0: only the start-up reads.
  int readback_every = 1;
  /// Count unanswered commands and never exceed the controller's buffer (PROTOCOLS.md). Off:
  /// the host floods the line as TR394's vor1 could, and the controller may FAULT.
  bool flow_control = true;

  /// The stabilizer's configuration; its `method` is replaced by `method` above.
  control::StabilizerConfig stabilizer{};
  /// Method switches during the run, in time order.
  std::vector<MethodSwitch> switches;

  double truth_period_s = 0.001;
};

/// Why a configuration cannot run; empty when it can.
std::string check(const SimConfig& config);

struct SimErrorStats {
  double rms_deg = 0, p95_deg = 0, max_deg = 0, mean_deg = 0;
  double rms_mm = 0, max_mm = 0;
};

struct SimResult {
  SimErrorStats all;                 ///< both cameras, every truth sample
  std::array<SimErrorStats, 2> camera{};  ///< left, right
  /// Mean error over the last 10% of the run minus the mean over the first 10%.
  double drift_deg = 0;
  std::array<double, 2> camera_drift_deg{};
  /// Per axis (tilt, left, right): the signed mean of (aim at the true pose - true angle) over
  /// the last 10% minus that over the first 10%: which way each axis wanders.
  std::array<double, 3> axis_drift_deg{};

  std::uint64_t samples = 0;            ///< VAL frames delivered to the stabilizer
  std::uint64_t rejected_frames = 0;    ///< VAL lines the host's decoder drops (out of range)
  std::uint64_t commands_sent = 0;      ///< every command written to the motor line
  std::uint64_t velocity_commands = 0;
  std::uint64_t readbacks = 0;          ///< P replies received
  std::uint64_t replaced_commands = 0;  ///< unsent velocities replaced by newer ones
  std::uint64_t dropped_commands = 0;   ///< velocities not sent while a fault was being cleared
  std::uint64_t faults = 0;             ///< FAULT entries of the controller (buffer overflows)
  std::uint64_t range_errors = 0;       ///< E2 replies
  std::uint64_t fault_errors = 0;       ///< E3 replies
  std::uint64_t limit_stops = 0;        ///< axes stopped by the controller's hard limits
  int max_unanswered = 0;
  double mean_sample_interval_s = 0;
  std::array<double, 3> max_abs_angle_deg{};   ///< true motor angles, per axis
  std::array<double, 3> min_angle_deg{};
  std::array<double, 3> max_angle_deg{};
  std::array<double, 3> max_abs_command_dps{};
  std::array<std::uint64_t, 10> status_counts{};  ///< steps by control::Status
};

/// One ground-truth sample, for time series.
struct SimTruthRecord {
  double t_s = 0;
  std::array<double, 2> error_deg{};
  std::array<double, 2> error_mm{};
  std::array<double, 3> motor_deg{};    ///< true angles
  std::array<double, 3> aim_deg{};      ///< the aim at the true pose (what would be exact)
  std::array<double, 3> command_dps{};  ///< the velocities last sent
  control::Status status = control::Status::no_data;
};

using SimTruthSink = std::function<void(const SimTruthRecord&)>;

/// Runs one simulation. Precondition: check(config) is empty.
SimResult run_simulation(const SimConfig& config, const SimTruthSink& sink = {});

}  // namespace gazed::sim
