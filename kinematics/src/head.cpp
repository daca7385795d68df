#include "gazed/kinematics/head.hpp"

#include <cmath>

namespace gazed::kin {

TiltPan tilt_pan_from_eye_from_camera(const Transform& eye_from_camera) {
  // TR259 8: E = Rot_x(phi) Trans(0,ALT,0) Rot_y(theta) Trans(0,0,AZ) has rotation
  // Rot_x(phi) Rot_y(theta), whose elements give phi = atan2(E21, E11), theta = atan2(E02, E00).
  const Mat3& e = eye_from_camera.linear();
  return TiltPan{std::atan2(e(2, 1), e(1, 1)), std::atan2(e(0, 2), e(0, 0))};
}

HeadModel::HeadModel(const HeadGeometry& geometry, const Loc& tool)
    : geometry_(geometry), tool_(tool) {
  t6_from_tool_ = relative_transform(tool_);
  tool_from_t6_ = rigid_inverse(t6_from_tool_);
  // JOINT_6_FLANGE is the TOOL frame VAL reports when TOOL = FLANGE_TOOL. With NULLTOOL this
  // is A8 = NULLTOOL^-1 FLANGE_TOOL = Rot_x(-90) (TR259 5, ERRATA conventions).
  tool_from_joint6_flange_ = tool_from_t6_ * relative_transform(flange_tool());
  const double x = geometry_.tool_x_offset, y = geometry_.tool_y_offset;
  // TR394 3.4: tr2 = A9 A10 = Trans(SIDE_OFFSET + TOOL_X_OFFSET, TOOL_Y_OFFSET, 0).
  joint6_flange_from_eye_left_ = trans(geometry_.left_offset + x, y, 0.0);
  joint6_flange_from_eye_right_ = trans(geometry_.right_offset + x, y, 0.0);
  tool_from_eye_left_ = tool_from_joint6_flange_ * joint6_flange_from_eye_left_;
  right_minus_left_ = geometry_.right_offset - geometry_.left_offset;
}

Transform HeadModel::lab_from_tool(const Loc& loc) const { return kin::lab_from_tool(loc); }

Transform HeadModel::lab_from_t6(const Loc& loc) const {
  return kin::lab_from_tool(loc) * tool_from_t6_;
}

Transform HeadModel::lab_from_joint6_flange(const Loc& loc) const {
  return kin::lab_from_tool(loc) * tool_from_joint6_flange_;
}

Transform HeadModel::lab_from_flange(const Loc& loc) const {
  return lab_from_joint6_flange(loc) *
         trans(geometry_.tool_x_offset, geometry_.tool_y_offset, geometry_.tool_z_offset);
}

Transform HeadModel::lab_from_eye(const Loc& loc, Side side) const {
  return lab_from_joint6_flange(loc) *
         (side == Side::left ? joint6_flange_from_eye_left_ : joint6_flange_from_eye_right_);
}

Transform HeadModel::eye_from_camera(double tilt, double pan) const {
  // TR259 6: A11 Rot_x(phi), A12 Trans(0,ALT,0), A13 Rot_y(theta), A14 Trans(0,0,AZ).
  return rot_x(tilt) * trans(0.0, geometry_.alt_offset, 0.0) * rot_y(pan) *
         trans(0.0, 0.0, geometry_.az_offset);
}

Transform HeadModel::lab_from_camera(const Loc& loc, const HeadAngles& head, Side side) const {
  return lab_from_eye(loc, side) * eye_from_camera(head.tilt, head.pan(side));
}

Vec3 HeadModel::flange_point_from_lab(const Loc& loc, const Vec3& point_lab) const {
  // TR394 eq. 4: p_j6f = TOOL(Loc)^-1 p_lab (with TOOL = FLANGE_TOOL, i.e. JOINT_6_FLANGE);
  // eq. 5: p_flange = Trans(-TOOL_X, -TOOL_Y, -TOOL_Z) p_j6f.
  const Vec3 p_j6f = rigid_inverse(lab_from_joint6_flange(loc)) * point_lab;
  return p_j6f - Vec3(geometry_.tool_x_offset, geometry_.tool_y_offset, geometry_.tool_z_offset);
}

Vec3 HeadModel::eye_point_from_lab(const Loc& loc, const Vec3& point_lab, Side side) const {
  return rigid_inverse(lab_from_eye(loc, side)) * point_lab;
}

TiltPan HeadModel::tilt_pan_from_lab_camera(const Loc& loc, const Transform& lab_from_camera,
                                            Side side) const {
  return tilt_pan_from_eye_from_camera(rigid_inverse(lab_from_eye(loc, side)) * lab_from_camera);
}

namespace {

/// The aim in EYE coordinates and the pieces its derivatives need (TR259 10 / TR394 3.4).
struct EyeAim {
  AimStatus status = AimStatus::ok;
  double tilt = 0, pan_left = 0, pan_right = 0;
  double h2 = 0, root = 0;  // y^2 + z^2 and sqrt(h^2 - ALT^2)
  double sin_tilt = 0, cos_tilt = 0;
  double w = 0;  // z cos(phi) - y sin(phi): the target's forward distance after tilting
};

EyeAim aim_eye(const HeadGeometry& g, const Vec3& e, double right_minus_left) {
  EyeAim r;
  // Beyond kMaxEyeCoordinateMm the squares below (and the Jacobian's products) overflow.
  if (!e.allFinite() || e.cwiseAbs().maxCoeff() > kMaxEyeCoordinateMm) {
    r.status = AimStatus::non_finite_input;
    return r;
  }
  const double y = e.y(), z = e.z();
  const double k = -g.alt_offset;  // ERRATA 6: asin(-ALT_OFFSET / h)
  r.h2 = y * y + z * z;
  if (z <= 0.0) {
    r.status = AimStatus::behind_head;
    return r;
  }
  if (r.h2 <= k * k) {
    r.status = AimStatus::inside_tilt_circle;
    return r;
  }
  r.root = std::sqrt(r.h2 - k * k);
  // phi = atan2(-y, z) - asin(k / h), with asin(k/h) = atan2(k, sqrt(h^2 - k^2)).
  r.tilt = std::atan2(-y, z) - std::atan2(k, r.root);
  r.sin_tilt = std::sin(r.tilt);
  r.cos_tilt = std::cos(r.tilt);
  r.w = z * r.cos_tilt - y * r.sin_tilt;
  const double x_left = e.x(), x_right = e.x() - right_minus_left;
  // ERRATA 4: theta = atan2(x_e, z_e cos(phi) - y_e sin(phi)). The optic axis starts AZ
  // in front of the pan axis, so the target must lie beyond it.
  const double range_left = std::hypot(x_left, r.w), range_right = std::hypot(x_right, r.w);
  if (r.w <= 0.0 || range_left <= g.az_offset || range_right <= g.az_offset) {
    r.status = AimStatus::behind_head;
    return r;
  }
  r.pan_left = std::atan2(x_left, r.w);
  r.pan_right = std::atan2(x_right, r.w);
  if (!g.tilt.contains(r.tilt)) {
    r.status = AimStatus::tilt_out_of_range;
  } else if (!g.pan.contains(r.pan_left) || !g.pan.contains(r.pan_right)) {
    r.status = AimStatus::pan_out_of_range;
  }
  return r;
}

AimResult to_result(const EyeAim& a) {
  AimResult r;
  r.status = a.status;
  const bool has_angles = a.status == AimStatus::ok || a.status == AimStatus::tilt_out_of_range ||
                          a.status == AimStatus::pan_out_of_range;
  if (has_angles) r.angles = HeadAngles{a.tilt, a.pan_left, a.pan_right};
  return r;
}

}  // namespace

AimResult HeadModel::aim_from_eye_left(const Vec3& e) const {
  return to_result(aim_eye(geometry_, e, right_minus_left_));
}

AimResult HeadModel::aim(const Loc& loc, const Vec3& target_lab) const {
  if (!loc.all_finite() || !target_lab.allFinite())
    return AimResult{{}, AimStatus::non_finite_input};
  // The same arithmetic as aim_and_jacobian, so that both give bit-identical angles.
  const Mat3 r = lab_from_tool_rotation(loc.o, loc.a, loc.t);
  const Vec3 u = r.transpose() * (target_lab - lab_position(loc));
  const Vec3 e = tool_from_eye_left_.linear().transpose() * (u - tool_from_eye_left_.translation());
  return aim_from_eye_left(e);
}

AimWithJacobian HeadModel::aim_and_jacobian(const Loc& loc, const Vec3& target_lab) const {
  AimWithJacobian out;
  if (!loc.all_finite() || !target_lab.allFinite()) {
    out.aim.status = AimStatus::non_finite_input;
    return out;
  }
  // lab_from_tool = (R, p) with R = C Rx(-o) Ry(a) Rz(t); tool_from_eye_left = (Q, q).
  // The target in TOOL is u = R^T (l - p) and in the left EYE e = Q^T (u - q) (TR394 3.4).
  const Mat3 ry = rot_y_matrix(loc.a), rz = rot_z_matrix(loc.t);
  const Mat3 ryz = ry * rz;
  const Mat3 r = lab_from_tool_rotation(loc.o, loc.a, loc.t);
  const Vec3 d = target_lab - lab_position(loc);
  const Vec3 u = r.transpose() * d;
  const Mat3 qt = tool_from_eye_left_.linear().transpose();
  const Vec3 e = qt * (u - tool_from_eye_left_.translation());

  const EyeAim a = aim_eye(geometry_, e, right_minus_left_);
  out.aim = to_result(a);
  if (a.status != AimStatus::ok && a.status != AimStatus::tilt_out_of_range &&
      a.status != AimStatus::pan_out_of_range)
    return out;

  // du/d(x,y,z) = -R^T. For the angles (K = skew of a unit axis, K v = axis x v):
  //   du/dt = -K_z u,  du/da = -Rz^T K_y (Rz u),  du/do = (Ry Rz)^T K_x (Ry Rz u).
  Eigen::Matrix<double, 3, 6> du;
  du.leftCols<3>() = -r.transpose();
  const Vec3 wa = rz * u;
  const Vec3 wo = ry * wa;
  du.col(3) = ryz.transpose() * Vec3(0.0, -wo.z(), wo.y());
  du.col(4) = -(rz.transpose() * Vec3(wa.z(), 0.0, -wa.x()));
  du.col(5) = Vec3(u.y(), -u.x(), 0.0);
  const Eigen::Matrix<double, 3, 6> de = qt * du;  // the right eye's de is the same

  // phi = atan2(-y, z) - asin(k/h), k = -ALT, h^2 = y^2 + z^2:
  //   dphi = [(-z dy + y dz) + k (y dy + z dz) / sqrt(h^2 - k^2)] / h^2
  const double y = e.y(), z = e.z(), k = -geometry_.alt_offset;
  const double dphi_dy = (-z + k * y / a.root) / a.h2;
  const double dphi_dz = (y + k * z / a.root) / a.h2;
  const Eigen::Matrix<double, 1, 6> dphi = dphi_dy * de.row(1) + dphi_dz * de.row(2);

  // w = z cos(phi) - y sin(phi);  dw = cos(phi) dz - sin(phi) dy - (z sin(phi) + y cos(phi)) dphi
  const Eigen::Matrix<double, 1, 6> dw =
      a.cos_tilt * de.row(2) - a.sin_tilt * de.row(1) - (z * a.sin_tilt + y * a.cos_tilt) * dphi;
  // theta = atan2(x, w);  dtheta = (w dx - x dw) / (x^2 + w^2)
  const double xl = e.x(), xr = e.x() - right_minus_left_;
  out.jacobian.row(0) = dphi;
  out.jacobian.row(1) = (a.w * de.row(0) - xl * dw) / (xl * xl + a.w * a.w);
  out.jacobian.row(2) = (a.w * de.row(0) - xr * dw) / (xr * xr + a.w * a.w);
  return out;
}

double HeadModel::optic_axis_error(const Loc& loc, const HeadAngles& head, Side side,
                                   const Vec3& point_lab) const {
  const Transform lab_from_cam = lab_from_camera(loc, head, side);
  const Vec3 to_point = point_lab - lab_from_cam.translation();
  const Vec3 axis = lab_from_cam.linear().col(2);
  return std::atan2(axis.cross(to_point).norm(), axis.dot(to_point));
}

double HeadModel::optic_axis_distance(const Loc& loc, const HeadAngles& head, Side side,
                                      const Vec3& point_lab) const {
  const Transform lab_from_cam = lab_from_camera(loc, head, side);
  const Vec3 p = rigid_inverse(lab_from_cam) * point_lab;
  return p.z() >= 0 ? std::hypot(p.x(), p.y()) : p.norm();
}

}  // namespace gazed::kin
