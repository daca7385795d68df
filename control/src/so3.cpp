#include "gazed/control/so3.hpp"

#include <algorithm>
#include <cmath>

namespace gazed::control {

kin::Mat3 so3_exp(const kin::Vec3& w) {
  const double theta2 = w.squaredNorm();
  kin::Mat3 k;
  k << 0, -w.z(), w.y(),  //
      w.z(), 0, -w.x(),   //
      -w.y(), w.x(), 0;
  double a, b;  // sin(theta)/theta and (1 - cos(theta))/theta^2
  if (theta2 < 1e-12) {
    a = 1.0 - theta2 / 6.0;
    b = 0.5 - theta2 / 24.0;
  } else {
    const double theta = std::sqrt(theta2);
    a = std::sin(theta) / theta;
    b = (1.0 - std::cos(theta)) / theta2;
  }
  return kin::Mat3::Identity() + a * k + b * (k * k);
}

kin::Vec3 so3_log(const kin::Mat3& r) {
  // 2 sin(theta) axis = vee(R - R^T); cos(theta) = (tr R - 1) / 2.
  const kin::Vec3 v(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1));
  const double c = std::clamp(0.5 * (r.trace() - 1.0), -1.0, 1.0);
  const double s = 0.5 * v.norm();
  if (c > -0.9) {
    const double theta = std::atan2(s, c);
    // theta / sin(theta), its series where sin(theta) vanishes
    const double f = s < 1e-8 ? 1.0 + theta * theta / 6.0 : theta / s;
    return 0.5 * f * v;
  }
  // Near pi the antisymmetric part is too small to carry the axis: take it from the symmetric
  // part, R + R^T - 2 cos(theta) I = 2 (1 - cos(theta)) a a^T, and its sign from v.
  const double theta = std::atan2(s, c);
  const kin::Mat3 m = (r + r.transpose() - 2.0 * c * kin::Mat3::Identity()) / (2.0 * (1.0 - c));
  int col = 0;
  m.diagonal().maxCoeff(&col);
  kin::Vec3 axis = m.col(col) / std::sqrt(std::max(m(col, col), 1e-300));
  if (axis.dot(v) < 0) axis = -axis;
  return theta * axis.normalized();
}

}  // namespace gazed::control
