#pragma once
// The aim-angle rates of a moving head, from the aim Jacobian's translation columns.
//
// The aim depends on the pose only through the target in TOOL, u = R^T (l - p) (TR394 3.4).
// For a head moving with LAB velocity v (of the TOOL origin p) and LAB angular velocity w
// (R' = [w]x R), and a target moving with l':
//     u' = -R^T (v + w x (l - p) - l'),
// so with J_p = d(aim)/d(x, y, z) = d(aim)/du (-R^T):
//     d(aim)/dt = J_p (v + w x (l - p) - l').
// This equals TR394 6.1's J (x', y', z', o', a', t') wherever O, A, T are differentiable, and
// stays exact at A = -90° where the o and t columns of J are dependent (ERRATA 3).

#include "gazed/kinematics/head.hpp"

#include <array>

namespace gazed::control {

using AxisArray = std::array<double, 3>;  ///< per axis: tilt, left pan, right pan

/// Aim rates (rad/s) from the aim Jacobian (TR394 3.4) at pose (p, R) and the rates above.
AxisArray aim_rate(const kin::AimJacobian& jacobian, const kin::Vec3& tool_origin_lab,
                   const kin::Vec3& velocity_lab_mm_s, const kin::Vec3& angular_velocity_lab,
                   const kin::Vec3& target_lab_mm, const kin::Vec3& target_velocity_lab_mm_s);

struct AimAndRate {
  kin::AimStatus status = kin::AimStatus::ok;
  AxisArray aim{};   ///< rad (meaningful when status is ok or *_out_of_range)
  AxisArray rate{};  ///< rad/s
};

/// The aim and its rates at a pose given as position and rotation (no O, A, T needed): the aim
/// depends on the pose only through the target in TOOL, u = R^T (l - p), so it is the
/// kinematics' aim_and_jacobian at the location (0, 0, 0, 0, 0, 0), whose rotation is
/// C = Rot_z(-90) Rot_y(90), with the target placed at C u; there J_p0 = -(d aim/du) C^T, so
/// the rates are J_p0 C R^T (v + w x (l - p) - l').
AimAndRate aim_and_rate_at_pose(const kin::HeadModel& head, const kin::Vec3& position_lab,
                                const kin::Mat3& lab_from_tool, const kin::Vec3& velocity_lab_mm_s,
                                const kin::Vec3& angular_velocity_lab, const kin::Vec3& target_lab_mm,
                                const kin::Vec3& target_velocity_lab_mm_s);

/// The aim alone at a pose given as position and rotation (as above, without the Jacobian).
kin::AimResult aim_at_pose(const kin::HeadModel& head, const kin::Vec3& position_lab,
                           const kin::Mat3& lab_from_tool, const kin::Vec3& target_lab_mm);

inline AxisArray to_array(const kin::HeadAngles& h) { return {h.tilt, h.pan_left, h.pan_right}; }
inline kin::HeadAngles to_head_angles(const AxisArray& a) { return {a[0], a[1], a[2]}; }

/// The VAL location of a pose given as position and rotation (canonical O, A, T: TR259 9 with
/// ERRATA 3). The aim of that location is the aim of the pose, whatever O, A, T branch.
kin::Loc loc_from_pose(const kin::Vec3& position_lab, const kin::Mat3& lab_from_tool);

}  // namespace gazed::control
