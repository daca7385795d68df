#pragma once
// The LAB-to-camera kinematic chain of the head (TR259 5-6 and 8, TR394 2-3), aim (TR394 3.2
// and 3.4 with ERRATA 4-6) and the closed-form Jacobian of the aim (TR394 3.4 and 9, ERRATA 9).
// frames.md beside this header is the map of every frame used here.

#include "gazed/common/enum_names.hpp"
#include "gazed/kinematics/head_geometry.hpp"
#include "gazed/kinematics/loc.hpp"
#include "gazed/kinematics/transform.hpp"

namespace gazed::kin {

enum class Side { left, right };
constexpr auto enum_names(Side) { return common::make_enum_names<Side>({"left", "right"}); }

/// Head configuration (TR394 2.1 "Head"): shared tilt phi and the two pans theta_L, theta_R, rad.
struct HeadAngles {
  double tilt = 0;
  double pan_left = 0;
  double pan_right = 0;
  double pan(Side s) const { return s == Side::left ? pan_left : pan_right; }
};

/// Why a target cannot be aimed at. Every non-ok result carries finite angles.
enum class AimStatus {
  ok,
  non_finite_input,    ///< a NaN or infinity in the location or the target, or a target
                       ///< farther than kMaxEyeCoordinateMm from the eye (arithmetic overflows)
  inside_tilt_circle,  ///< within |ALT_OFFSET| of the tilt axis: no tangent optic axis exists
  behind_head,         ///< behind the eye plane (z_e <= 0) or behind a camera's pan axis
  tilt_out_of_range,   ///< aimable, but the tilt is outside the configured range
  pan_out_of_range,    ///< aimable, but a pan is outside the configured range
};
constexpr auto enum_names(AimStatus) {
  return common::make_enum_names<AimStatus>(
      {"ok", "non-finite input", "target inside the tilt offset circle", "target behind the head",
       "tilt out of range", "pan out of range"});
}
constexpr const char* to_string(AimStatus s) { return common::enum_c_str(s, "unknown"); }

/// Largest |coordinate| (mm) of a target in EYE coordinates that aim accepts: squares and the
/// Jacobian's products stay finite below it. Physical targets are many orders of magnitude closer.
inline constexpr double kMaxEyeCoordinateMm = 1e150;

struct AimResult {
  HeadAngles angles;  ///< meaningful for ok and *_out_of_range; zeros otherwise
  AimStatus status = AimStatus::ok;
  bool ok() const { return status == AimStatus::ok; }
};

/// d(tilt, pan_left, pan_right) / d(x, y, z, o, a, t): rad per mm and rad per rad.
using AimJacobian = Eigen::Matrix<double, 3, 6>;

struct AimWithJacobian {
  AimResult aim;
  AimJacobian jacobian = AimJacobian::Zero();  ///< zero unless aim.status is ok or *_out_of_range
};

/// Tilt and pan read back from a camera frame expressed in EYE coordinates (TR259 8).
struct TiltPan {
  double tilt;
  double pan;
};
TiltPan tilt_pan_from_eye_from_camera(const Transform& eye_from_camera);

/// The head on the arm: constant geometry plus the TOOL VAL is set to (TR394 2.1).
/// All members are pure functions of their arguments; construction precomputes constants.
class HeadModel {
 public:
  explicit HeadModel(const HeadGeometry& geometry = HeadGeometry{}, const Loc& tool = nulltool());

  const HeadGeometry& geometry() const { return geometry_; }
  const Loc& tool() const { return tool_; }

  // --- Frames, each from a VAL location of TOOL (TR259 Table 1, TR394 2.1 and 3.4) ---
  /// A1..A7: TOOL in LAB, TOOL(Loc).
  Transform lab_from_tool(const Loc& loc) const;
  /// A1..A6: T6 in LAB.
  Transform lab_from_t6(const Loc& loc) const;
  /// JOINT_6_FLANGE in LAB: T6 with TOOL = FLANGE_TOOL (TR394 2.2; TR259's FLANGE).
  Transform lab_from_joint6_flange(const Loc& loc) const;
  /// FLANGE (TR394 2.2): JOINT_6_FLANGE translated by (TOOL_X, TOOL_Y, TOOL_Z).
  Transform lab_from_flange(const Loc& loc) const;
  /// EYE of one camera (TR394 3.4, T_10,1 inverted): where the aim formulas hold.
  Transform lab_from_eye(const Loc& loc, Side side) const;
  /// The camera frame in EYE, A11..A14 of TR259 6: Rot_x(tilt) Trans(0,ALT,0) Rot_y(pan)
  /// Trans(0,0,AZ).
  Transform eye_from_camera(double tilt, double pan) const;
  /// The camera frame (z = optic axis, x right, y down) in LAB.
  Transform lab_from_camera(const Loc& loc, const HeadAngles& head, Side side) const;

  /// TR394 eqs. 4-5: a LAB point in FLANGE.
  Vec3 flange_point_from_lab(const Loc& loc, const Vec3& point_lab) const;
  /// A LAB point in EYE coordinates, e = EYE^-1 l (TR394 3.4).
  Vec3 eye_point_from_lab(const Loc& loc, const Vec3& point_lab, Side side) const;

  /// (tilt, pan) of one camera from its frame in LAB, at a location (TR259 8).
  TiltPan tilt_pan_from_lab_camera(const Loc& loc, const Transform& lab_from_camera,
                                   Side side) const;

  // --- Aim (TR394 3.2/3.4, ERRATA 4-6) ---
  /// The head angles that put a LAB target on both optic axes, or why not.
  AimResult aim(const Loc& loc, const Vec3& target_lab) const;
  /// Aim from the target in the left EYE frame (the right differs by an x shift only).
  AimResult aim_from_eye_left(const Vec3& target_in_eye_left) const;
  /// Aim and its closed-form Jacobian with respect to (x, y, z, o, a, t), sharing the work.
  AimWithJacobian aim_and_jacobian(const Loc& loc, const Vec3& target_lab) const;

  /// The angle (rad) between a camera's optic axis and the line from its origin to a point.
  double optic_axis_error(const Loc& loc, const HeadAngles& head, Side side,
                          const Vec3& point_lab) const;
  /// Perpendicular distance (mm) of a point from a camera's optic axis (the ray z >= 0).
  double optic_axis_distance(const Loc& loc, const HeadAngles& head, Side side,
                             const Vec3& point_lab) const;

 private:
  HeadGeometry geometry_;
  Loc tool_;
  Transform t6_from_tool_;
  Transform tool_from_t6_;
  Transform tool_from_joint6_flange_;
  Transform joint6_flange_from_eye_left_;
  Transform joint6_flange_from_eye_right_;
  Transform tool_from_eye_left_;
  double right_minus_left_;  ///< EYE_R = EYE_L Trans(right_minus_left, 0, 0)
};

}  // namespace gazed::kin
