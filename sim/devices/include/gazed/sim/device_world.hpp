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
#include "gazed/sim/rng.hpp"
#include "gazed/sim/scenario.hpp"
#include "gazed/sim/truth.hpp"
#include "gazed/sim/val_sensor.hpp"

#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace gazed::sim {

/// Faults the world injects (gazesim serve flags). Rates are per second of simulated time or
/// per byte; every draw comes from the seed, so a run is reproducible.
struct FaultConfig {
  double garbage_per_s = 0;       ///< bursts of 1-40 random bytes inserted on the VAL line
  double bitflip_per_byte = 0;    ///< probability that a VAL byte has one bit flipped
  double drop_frame_prob = 0;     ///< probability that a VAL frame is not sent at all
  double truncate_frame_prob = 0; ///< probability that a VAL frame loses its tail (and CR LF)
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
  int val_close_count = 0;  ///< 0: unlimited
};

struct DeviceWorldConfig {
  std::string scenario = "circle";
  std::uint64_t seed = 1;
  kin::HeadGeometry geometry{};
  ValSensorConfig val{};
  MotorControllerConfig motor{};
  double motor_baud = 9600;
  double motor_bits_per_byte = 10;
  /// The motors' angles at the start (the head somewhere, not on target), deg.
  std::array<double, 3> initial_motor_deg{0, 0, 0};
  FaultConfig faults{};
  double truth_period_s = 0.001;
  /// Ground truth is accumulated only while the world says the host should be on target: from
  /// this time on (the start-up slew excluded), s.
  double truth_from_s = 0;
};

/// Summary of the ground truth, as gazesim prints it.
struct WorldStats {
  double rms_deg = 0, p95_deg = 0, max_deg = 0, drift_deg = 0, mean_deg = 0;
  double rms_mm = 0, max_mm = 0;
  std::uint64_t truth_samples = 0;
  std::uint64_t val_frames = 0;
  std::uint64_t commands_received = 0;  ///< motor command lines the controller got
  std::uint64_t velocity_commands = 0;
  std::uint64_t faults = 0;             ///< FAULT entries (buffer overflows)
  std::uint64_t range_errors = 0;
  std::uint64_t syntax_errors = 0;      ///< E1 answered
  std::uint64_t injected_garbage_bytes = 0, injected_bitflips = 0, dropped_frames = 0, truncated_frames = 0;
  std::uint64_t val_closures = 0;
  std::array<double, 3> max_abs_angle_deg{};
  std::array<double, 3> max_abs_velocity_dps{};
};

/// Chunks the devices put on the lines, with the time their last byte reaches the host.
struct Delivery {
  double t_s = 0;
  std::string bytes;
};

class DeviceWorld {
 public:
  /// `config.scenario` must be a known scenario name (scenario_names()).
  DeviceWorld(const DeviceWorldConfig& config, double t0_s = 0);

  /// Bytes the host wrote to the VAL line at t_s (probocom requests; ignored by robotalk).
  void host_to_val(double t_s, std::string_view bytes);
  /// Bytes the host wrote to the motor line at t_s. They cross the line at its baud rate
  /// (behind whatever is still on the wire) and reach the controller's decoder byte by byte.
  void host_to_motor(double t_s, std::string_view bytes);

  /// A burst of `n` velocity commands reaching the controller at once at t_s (another program
  /// writing on the line at a higher rate, or a host that does not count its commands): with
  /// n > 8 the buffer overflows and the controller enters FAULT (PROTOCOLS.md).
  void flood_controller(double t_s, int n);

  /// Moves the world to t_s: VAL frames, controller ticks and replies, truth samples, faults.
  void advance(double t_s);
  /// The next time advance() has something to do.
  double next_event_s() const;

  /// What reached the host by the last advance() (taken).
  std::vector<Delivery> take_val();
  std::vector<Delivery> take_motor();

  /// The VAL device is away now (FaultConfig::val_close_*): the pty server closes the device.
  bool val_closed() const { return val_closed_; }

  const WorldStats& stats() const { return stats_; }
  /// Finishes the statistics (p95, drift) from what was accumulated.
  WorldStats summary() const;
  const MotorController& controller() const { return controller_; }
  const Scenario& scenario() const { return *scenario_; }
  /// The true pose of TOOL as a VAL location, and the current target.
  kin::Loc true_loc(double t_s) const;
  kin::Vec3 target(double t_s) const { return scenario_->target(t_s).position_lab; }
  double time_s() const { return t_; }
  /// The last truth sample: gaze error of each camera, deg.
  std::array<double, 2> last_error_deg() const { return last_error_deg_; }

 private:
  void emit_val(const ValFrame& frame);
  void inject_garbage(double t_s);
  void motor_byte_arrives(char byte, double t_s);
  void deliver_replies(std::vector<TimedReply>& replies);
  void truth_at(double t_s);
  bool motor_silent(double t_s) const;
  double val_next_close_s() const;

  DeviceWorldConfig config_;
  std::unique_ptr<Scenario> scenario_;
  kin::HeadModel head_;
  TruthEvaluator truth_;
  ValSensor sensor_;
  MotorController controller_;
  drivers::MotorCommandDecoder command_decoder_;
  drivers::ProbocomRequestDecoder request_decoder_;
  Rng fault_rng_;
  double t_ = 0;

  // Host -> controller bytes on the wire: (arrival time, byte).
  std::deque<std::pair<double, char>> motor_in_;
  double motor_in_free_s_ = 0;  // when the host->controller wire is free
  double motor_out_free_s_ = 0; // when the controller->host wire is free
  std::vector<Delivery> val_out_, motor_out_;
  std::vector<TimedReply> replies_;

  // probocom: requests whose last byte has reached VAL, waiting for VAL's answer.
  std::deque<ValFrame> probocom_answers_;
  double next_garbage_s_ = 0;
  double next_truth_s_ = 0;
  bool val_closed_ = false;
  double val_close_until_s_ = 0;
  int val_closes_done_ = 0;

  WorldStats stats_;
  std::vector<float> errors_deg_;  // every truth sample, both cameras
  double sum_sq_deg_ = 0, sum_sq_mm_ = 0, sum_deg_ = 0;
  std::array<double, 2> last_error_deg_{};
};

}  // namespace gazed::sim
