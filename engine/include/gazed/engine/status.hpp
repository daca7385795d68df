#pragma once
// The engine's status as a type (Engine::status): everything the control socket's `status`
// shows of the engine. The daemon's JSON adapter (daemon/control_json.hpp) writes it out.

#include "gazed/control/stabilizer.hpp"
#include "gazed/drivers/motor_link.hpp"
#include "gazed/drivers/protocol_types.hpp"
#include "gazed/engine/latency.hpp"
#include "gazed/engine/observations.hpp"
#include "gazed/engine/supervisor.hpp"
#include "gazed/engine/val_ingest.hpp"
#include "gazed/kinematics/transform.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace gazed::engine {

/// The last sample the gate accepted.
struct SampleStatus {
  std::array<double, 6> loc_val{};  ///< X, Y, Z mm, O, A, T deg (VAL's units)
  drivers::ValSample::Kind kind = drivers::ValSample::Kind::compound;
  double age_ms = 0;  ///< since its stamp
};

/// The VAL line's counters.
struct ValStatus {
  std::uint64_t frames = 0;                    ///< samples the gate accepted
  std::uint64_t ignored_non_finite = 0;        ///< frames whose location is not finite
  std::uint64_t implausible_motion = 0;        ///< refused by the speed gate
  std::uint64_t implausible_acceleration = 0;  ///< refused by the acceleration gate
  std::uint64_t inconsistent = 0;              ///< held by the residual gate, then shown to lie
  std::uint64_t confirmed_late = 0;  ///< held by the residual gate, then confirmed (one late)
  ValLineCounters line;              ///< the codec's rejects, skipped bytes, polls
};

/// One motor line.
struct MotorLineStatus {
  std::string name;  ///< port_name(): "motor", or "motor.T" ...
  drivers::MotorLinkState state = drivers::MotorLinkState::ok;
  int unanswered = 0;
  drivers::MotorLinkEventCounters events;
  drivers::MotorReplyRejectCounters rejects;
  bool up = false;  ///< the line is open (a lost one is reopened with backoff)
  /// Replies that answered a command (K, P, Q).
  std::uint64_t frames() const {
    return events[drivers::MotorLinkEvent::ack] + events[drivers::MotorLinkEvent::position_reply] +
           events[drivers::MotorLinkEvent::state_reply];
  }
};

/// Issue 16: one axis's timing as identified (control/timing_identifier.hpp), and what the
/// prediction uses.
struct AxisTimingStatus {
  control::TimingEstimate identified;
  double dead_time_used_s = 0;  ///< in force (configured, or learned once confident)
  double lag_used_s = 0;
  /// The head's lag behind the aim: the least-squares fit of the error against the aim's rate
  /// over the last seconds at the read-backs, s; none while undetermined.
  std::optional<double> lag_behind_aim_s;
};

struct Status {
  Phase phase = Phase::starting;
  std::string phase_reason;  ///< may be empty
  control::Method mode = control::Method::predictive;
  kin::Vec3 target_lab_mm = kin::Vec3::Zero();  ///< where the target is now
  kin::Vec3 target_velocity_lab_mm_s = kin::Vec3::Zero();
  std::optional<SampleStatus> last_sample;
  /// The head's kinematic angles (motor angles minus the offsets), deg; none while an axis
  /// angle is unknown.
  std::optional<std::array<double, 3>> head_deg;
  /// The stabilizer's last active step: the aim minus the axis model's angle, both at the
  /// moment its commands take effect, deg (the error it corrects; `gazectl watch` prints it);
  /// none unless that step was ok.
  std::optional<std::array<double, 3>> aim_error_deg;
  std::array<double, 3> commanded_dps{};  ///< tilt, left, right
  std::array<double, 3> calibration_offsets_deg{};
  std::array<AxisTimingStatus, 3> timing{};  ///< tilt, left, right
  bool timing_learned = false;               ///< motors.timing
  control::Status stabilizer_status = control::Status::no_data;
  ValStatus val;
  std::vector<MotorLineStatus> motor_lines;
  std::uint64_t motor_faults = 0;
  std::uint64_t aims = 0;
  std::string last_error;  ///< the last warning or error event; empty: none
  /// A sample's stamp to the next write to each motor line completing (Engine::on_written):
  /// the engine's own time, the wait for the window when it is full, and the write.
  LatencyHistogram latency;
  /// Each velocity command's wait for the controller: from the stamp of the sample it was
  /// computed for to the motor link's window letting it out, on the engine's clock. One count
  /// per command released (one replaced by a newer before it went counts as the newer; one
  /// dropped by a stop or replaced by a slew is not counted).
  LatencyHistogram motor_wait;
  /// The target stream (observe); none until an observation has come.
  std::optional<TrackerStatus> tracker;
};

}  // namespace gazed::engine
