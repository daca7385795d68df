#include "gazed/kinematics/loc.hpp"

#include <cmath>

namespace gazed::kin {

Loc Loc::from_val(double x_mm, double y_mm, double z_mm, double o_deg, double a_deg, double t_deg) {
  return Loc{x_mm, y_mm, z_mm, deg_to_rad(o_deg), deg_to_rad(a_deg), deg_to_rad(t_deg)};
}

Loc Loc::from_val(const std::array<double, 6>& v) {
  return from_val(v[0], v[1], v[2], v[3], v[4], v[5]);
}

std::array<double, 6> Loc::to_val() const {
  return {x, y, z, rad_to_deg(o), rad_to_deg(a), rad_to_deg(t)};
}

Eigen::Matrix<double, 6, 1> Loc::vector() const {
  Eigen::Matrix<double, 6, 1> v;
  v << x, y, z, o, a, t;
  return v;
}

Loc Loc::from_vector(const Eigen::Matrix<double, 6, 1>& v) {
  return Loc{v(0), v(1), v(2), v(3), v(4), v(5)};
}

bool Loc::all_finite() const {
  return std::isfinite(x) && std::isfinite(y) && std::isfinite(z) && std::isfinite(o) &&
         std::isfinite(a) && std::isfinite(t);
}

Mat3 lab_from_tool_rotation(double o, double a, double t) {
  // Rot_z(-90) Rot_y(90) is T6's orientation at zero joint angles (ERRATA conventions):
  // its columns are T6's axes in LAB: X = -Z_lab, Y = X_lab, Z = -Y_lab (TR259 3.2).
  static const Mat3 lab_from_t6_zero = rot_z_matrix(deg_to_rad(-90)) * rot_y_matrix(deg_to_rad(90));
  return lab_from_t6_zero * rot_x_matrix(-o) * rot_y_matrix(a) * rot_z_matrix(t);
}

Transform lab_from_tool(const Loc& loc) {
  Transform lab_from_tool = Transform::Identity();
  lab_from_tool.linear() = lab_from_tool_rotation(loc.o, loc.a, loc.t);
  lab_from_tool.translation() = lab_position(loc);
  return lab_from_tool;
}

Loc loc_from_lab_from_tool(const Transform& lab_from_tool) {
  const Mat3& d = lab_from_tool.linear();  // TR259 9's D
  const Vec3 p = lab_from_tool.translation();
  Loc loc{p.x(), p.y(), p.z(), 0, 0, 0};

  // cos A >= 0 branch: D20 = -cA cT, D21 = cA sT, D22 = -sA.
  const double ca = std::hypot(d(2, 0), d(2, 1));
  if (ca < kGimbalEpsilon) {
    // A = ±90°. With T = 0, D00 = -sO sA, D01 = cO (TR259 9's D).
    loc.a = d(2, 2) > 0 ? -kPi / 2 : kPi / 2;
    const double sa = std::sin(loc.a);
    loc.t = 0.0;
    // wrap_pi: atan2 may return -pi, outside the documented (-180, 180].
    loc.o = wrap_pi(std::atan2(-d(0, 0) * sa, d(0, 1)));
    return loc;
  }
  // ERRATA 3: T = atan2(D21, -D20); the printed atan2(D21, D20) gives 180° - T.
  loc.t = std::atan2(d(2, 1), -d(2, 0));
  const double st = std::sin(loc.t), ct = std::cos(loc.t);
  loc.a = std::atan2(-d(2, 2), st * d(2, 1) - ct * d(2, 0));
  loc.o = std::atan2(st * d(1, 0) + ct * d(1, 1), st * d(0, 0) + ct * d(0, 1));
  loc.o = wrap_pi(loc.o);
  loc.t = wrap_pi(loc.t);
  return loc;
}

Transform relative_transform(const Loc& rel) {
  Transform t6_from_tool = Transform::Identity();
  t6_from_tool.linear() = rot_x_matrix(-rel.o) * rot_y_matrix(rel.a) * rot_z_matrix(rel.t);
  t6_from_tool.translation() = Vec3(rel.x, rel.y, rel.z);
  return t6_from_tool;
}

Loc nulltool() { return Loc::from_val(0, 0, 0, 90, -90, 0); }
Loc flange_tool() { return Loc::from_val(0, 0, 0, -180, 0, -90); }

}  // namespace gazed::kin
