#pragma once
// The aim Jacobian by central differences: 12 evaluations of HeadModel::aim. The
// library-independent check of the closed form (TR394 9, ERRATA 9), shared by the tests and by
// bench/kinematics (which times it against aim_and_jacobian).

#include "gazed/kinematics/head.hpp"

namespace gazed::kin::testing {

/// d(tilt, pan_left, pan_right) / d(x, y, z, o, a, t) by central differences, with steps
/// h_mm on x, y, z and h_rad on o, a, t. The aim must succeed (ok or *_out_of_range) on both
/// sides of every step; returns false otherwise.
inline bool central_difference_jacobian(const HeadModel& head, const Loc& loc, const Vec3& target_lab,
                                        AimJacobian& jacobian, double h_mm = 1e-3,
                                        double h_rad = 1e-6) {
  const Eigen::Matrix<double, 6, 1> q = loc.vector();
  for (int c = 0; c < 6; ++c) {
    const double h = c < 3 ? h_mm : h_rad;
    Eigen::Matrix<double, 6, 1> qp = q, qm = q;
    qp(c) += h;
    qm(c) -= h;
    const double step = qp(c) - qm(c);  // the step actually taken, after rounding
    const AimResult p = head.aim(Loc::from_vector(qp), target_lab);
    const AimResult m = head.aim(Loc::from_vector(qm), target_lab);
    const auto has_angles = [](const AimResult& r) {
      return r.status == AimStatus::ok || r.status == AimStatus::tilt_out_of_range ||
             r.status == AimStatus::pan_out_of_range;
    };
    if (!has_angles(p) || !has_angles(m)) return false;
    jacobian(0, c) = (p.angles.tilt - m.angles.tilt) / step;
    jacobian(1, c) = (p.angles.pan_left - m.angles.pan_left) / step;
    jacobian(2, c) = (p.angles.pan_right - m.angles.pan_right) / step;
  }
  return true;
}

}  // namespace gazed::kin::testing
