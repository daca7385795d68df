#pragma once
// What the operator can ask of the engine, as types (docs/daemon.md "Control socket"): the
// control socket's requests once the daemon's JSON adapter has read them. A new request is a
// type here, its handling in Engine::command (commands.cpp), its JSON in daemon/control_json
// and its verb in gazectl.

#include "gazed/control/stabilizer.hpp"
#include "gazed/engine/observations.hpp"
#include "gazed/engine/status.hpp"
#include "gazed/kinematics/axis.hpp"
#include "gazed/kinematics/head.hpp"

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace gazed::engine {

/// `status`: the engine's status.
struct StatusQuery {};
/// `target`: a new LAB target (mm) moving with a constant LAB velocity (mm/s) from now on,
/// if the head can aim at it from the last sample's pose; dry_run: only judge it.
struct SetTarget {
  kin::Vec3 lab_mm = kin::Vec3::Zero();
  kin::Vec3 velocity_lab_mm_s = kin::Vec3::Zero();
  bool dry_run = false;
};
/// `mode`: switch the stabilization method at the next sample, bumplessly.
struct SetMode {
  control::Method method = control::Method::predictive;
};
/// `hold`: stop the motors and hold until resume.
struct Hold {};
/// `resume`: re-aim at the target and stabilize (only while holding).
struct Resume {};
/// `jog`: hold, then slew one axis (TR394 6.2's eyejoy). By `deg` from where the axis is
/// going (the destination of the jog or parallel before, while holding; else its present
/// angle), or to `deg` (the motor's angle, as jog and parallel replies give it) when
/// `absolute`.
struct Jog {
  kin::Axis axis = kin::Axis::tilt;
  double deg = 0;
  bool absolute = false;
};
/// `parallel`: hold, then slew both pans to parallel and the tilt level, every axis to its
/// kinematic zero under the calibration (TR394 6.2's "ex parallel": the two-dots check).
struct Parallel {};
/// `zero`: while holding, the present angles become straight ahead and parallel (the
/// calibration), saved before they apply (EngineSetup::save_calibration).
struct Zero {};

using Command =
    std::variant<StatusQuery, SetTarget, SetMode, Hold, Resume, Jog, Parallel, Zero, Observe>;

/// How a target command was judged.
struct TargetAim {
  bool reachable = false;
  bool dry_run = false;
  /// The kinematic aim: tilt, left, right (reachable, or an angle out of range); none when
  /// the target cannot be aimed at at all (behind the head, inside the tilt circle, ...).
  std::optional<std::array<double, 3>> angles_deg;
  std::array<bool, 3> in_range{};  ///< each angle within head.tilt_range_deg / pan_range_deg
  kin::AimStatus status = kin::AimStatus::ok;
};

/// The engine's answer to a command.
struct Reply {
  bool ok = false;
  std::string message;           ///< what was done (may be empty)
  std::string error;             ///< why not, when !ok
  std::optional<TargetAim> aim;  ///< SetTarget once judged
  std::optional<Status> status;  ///< StatusQuery
  std::vector<Slew> slews;       ///< Jog (one), Parallel (three)
  /// Zero: the offsets now in effect (tilt, left, right, deg).
  std::optional<std::array<double, 3>> calibration_deg;
  std::optional<ObservationReply> observation;  ///< Observe
};

/// The refusals of a command's values, the same whether it came as JSON or typed.
inline constexpr std::string_view kBadTargetPosition =
    "target: target_lab_mm must be three finite numbers (mm)";
inline constexpr std::string_view kBadTargetVelocity =
    "target: velocity_lab_mm_s must be three finite numbers (mm/s)";
inline constexpr std::string_view kBadJogDeg = "jog: deg must be a finite number";

/// The axis names of `jog`: "tilt", "left", "right".
const char* jog_axis_name(kin::Axis axis);
std::optional<kin::Axis> jog_axis_from_name(std::string_view name);

}  // namespace gazed::engine
