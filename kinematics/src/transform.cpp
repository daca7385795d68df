#include "gazed/kinematics/transform.hpp"

#include <cmath>

namespace gazed::kin {

double wrap_pi(double rad) {
  double w = std::remainder(rad, 2.0 * kPi);  // in [-pi, pi]
  if (w <= -kPi) w += 2.0 * kPi;
  return w;
}

Mat3 rot_x_matrix(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat3 r;
  r << 1, 0, 0,  //
      0, c, -s,  //
      0, s, c;
  return r;
}

Mat3 rot_y_matrix(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat3 r;
  r << c, 0, s,  //
      0, 1, 0,   //
      -s, 0, c;
  return r;
}

Mat3 rot_z_matrix(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat3 r;
  r << c, -s, 0,  //
      s, c, 0,    //
      0, 0, 1;
  return r;
}

namespace {
Transform from_rotation(const Mat3& r) {
  Transform t = Transform::Identity();
  t.linear() = r;
  return t;
}
}  // namespace

Transform rot_x(double a) { return from_rotation(rot_x_matrix(a)); }
Transform rot_y(double a) { return from_rotation(rot_y_matrix(a)); }
Transform rot_z(double a) { return from_rotation(rot_z_matrix(a)); }

Transform trans(double x, double y, double z) { return trans(Vec3(x, y, z)); }
Transform trans(const Vec3& p) {
  Transform t = Transform::Identity();
  t.translation() = p;
  return t;
}

Transform rigid_inverse(const Transform& parent_from_child) {
  Transform child_from_parent = Transform::Identity();
  child_from_parent.linear() = parent_from_child.linear().transpose();
  child_from_parent.translation() = -(child_from_parent.linear() * parent_from_child.translation());
  return child_from_parent;
}

Transform transform_from_matrix(const Eigen::Matrix4d& m) {
  Transform t = Transform::Identity();
  t.linear() = m.topLeftCorner<3, 3>();
  t.translation() = m.topRightCorner<3, 1>();
  return t;
}

bool is_rigid(const Eigen::Matrix4d& m, double tol) {
  if (!m.allFinite()) return false;
  const Mat3 r = m.topLeftCorner<3, 3>();
  if (((r.transpose() * r) - Mat3::Identity()).cwiseAbs().maxCoeff() > tol) return false;
  if (std::abs(r.determinant() - 1.0) > tol) return false;
  const Eigen::RowVector4d last = m.row(3);
  return (last - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() <= tol;
}

}  // namespace gazed::kin
