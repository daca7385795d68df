#pragma once
// Homogeneous rigid transforms: TR259 section 14's rigid transformation library.
//
// Conventions (ERRATA.md "Conventions"): right-handed rotations, column vectors, chains
// post-multiplied, and a frame's matrix maps coordinates in that frame to its parent.
// A transform is named by the frames it joins: `lab_from_tool * point_in_tool` is the point
// in LAB. Angles are radians; lengths are millimetres.

#include <Eigen/Geometry>

#include <numbers>

namespace gazed::kin {

using Transform = Eigen::Isometry3d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

inline constexpr double kPi = std::numbers::pi;
constexpr double deg_to_rad(double deg) { return deg * (kPi / 180.0); }
constexpr double rad_to_deg(double rad) { return rad * (180.0 / kPi); }

/// Wraps an angle into (-pi, pi].
double wrap_pi(double rad);

/// Rot_x(a): rotation about x by a (rad).
Mat3 rot_x_matrix(double a);
Mat3 rot_y_matrix(double a);
Mat3 rot_z_matrix(double a);

Transform rot_x(double a);
Transform rot_y(double a);
Transform rot_z(double a);
/// Trans(x, y, z), mm.
Transform trans(double x, double y, double z);
Transform trans(const Vec3& p);

/// Rigid inverse (R^T, -R^T p), exact for a rigid transform (no general 4x4 inversion).
Transform rigid_inverse(const Transform& parent_from_child);

/// The 4x4 matrix of a transform, row-major access m(r, c).
inline Eigen::Matrix4d matrix_of(const Transform& t) { return t.matrix(); }

/// A transform from a 4x4 homogeneous matrix; the caller checks it is rigid (see is_rigid).
Transform transform_from_matrix(const Eigen::Matrix4d& m);

/// True when m's rotation block is orthonormal with det +1 and its last row is (0,0,0,1),
/// each to within tol.
bool is_rigid(const Eigen::Matrix4d& m, double tol = 1e-6);

}  // namespace gazed::kin
