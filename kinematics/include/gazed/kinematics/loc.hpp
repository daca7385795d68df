#pragma once
// VAL locations (compound transformations) and the TOOL transform they denote.
//
// TR259 sections 7 and 9, with ERRATA items 1-3:
//   lab_from_tool = TOOL(Loc) = Trans(X,Y,Z) Rot_z(-90) Rot_y(90) Rot_x(-O) Rot_y(A) Rot_z(T)
// The translation is leftmost (ERRATA 2), the first rotation is Rot_z(-90) (ERRATA 1), and the
// inverse takes T = atan2(D21, -D20) (ERRATA 3).

#include "gazed/kinematics/transform.hpp"

#include <array>

namespace gazed::kin {

/// A VAL location (X, Y, Z, O, A, T). Inside the core: x, y, z in mm and o, a, t in radians.
/// VAL itself (and every boundary of gazed) shows O, A, T in degrees: use from_val / to_val.
struct Loc {
  double x = 0, y = 0, z = 0;  ///< mm, LAB position of the TOOL origin
  double o = 0, a = 0, t = 0;  ///< rad: orientation, altitude, twist

  /// From VAL's units: mm and degrees.
  static Loc from_val(double x_mm, double y_mm, double z_mm, double o_deg, double a_deg,
                      double t_deg);
  static Loc from_val(const std::array<double, 6>& val);
  /// To VAL's units: mm and degrees.
  std::array<double, 6> to_val() const;
  /// As a 6-vector (x, y, z mm; o, a, t rad): the Jacobian's column order.
  Eigen::Matrix<double, 6, 1> vector() const;
  static Loc from_vector(const Eigen::Matrix<double, 6, 1>& v);
  bool all_finite() const;
};

/// TOOL's origin in LAB: (X, Y, Z), mm.
inline Vec3 lab_position(const Loc& loc) { return Vec3(loc.x, loc.y, loc.z); }

/// TOOL's orientation in LAB: Rot_z(-90) Rot_y(90) Rot_x(-O) Rot_y(A) Rot_z(T) (ERRATA
/// conventions).
Mat3 lab_from_tool_rotation(double o, double a, double t);

/// TOOL(Loc): maps TOOL coordinates to LAB (TR259 7, ERRATA 1-2).
Transform lab_from_tool(const Loc& loc);

/// The O, A, T (and X, Y, Z) of a TOOL transform: TR259 9 with ERRATA 3.
///
/// The branch is cos(A) >= 0, so A is in [-90°, 90°]; O and T are in (-180°, 180°].
/// Canonical choice at the singularity |cos A| < kGimbalEpsilon (A = ±90°, the normal head
/// pose A = -90°): only O + T (A = -90°) or O - T (A = +90°) is determined, and T = 0 is
/// returned with O carrying the whole rotation about the approach axis. The transform
/// round-trips exactly either way; an angle triple need not.
Loc loc_from_lab_from_tool(const Transform& lab_from_tool);

/// |cos A| below which A is treated as exactly ±90° by loc_from_lab_from_tool.
inline constexpr double kGimbalEpsilon = 1e-12;

/// A relative location of TOOL with respect to T6 (VAL's `TOOL` setting): the O, A, T part
/// alone, Trans(X,Y,Z) Rot_x(-O) Rot_y(A) Rot_z(T) (ERRATA conventions). Returns t6_from_tool.
Transform relative_transform(const Loc& rel);

/// VAL's default TOOL, (0, 0, 0, 90, -90, 0): TOOL parallel to LAB at zero joint angles.
Loc nulltool();
/// FLANGE_TOOL, (0, 0, 0, -180, 0, -90): TOOL set to the JOINT_6_FLANGE frame (TR394 2.1).
Loc flange_tool();

}  // namespace gazed::kin
