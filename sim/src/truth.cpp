#include "gazed/sim/truth.hpp"

#include <cmath>

namespace gazed::sim {

TruthEvaluator::TruthEvaluator(const kin::HeadModel& head) : g_(head.geometry()) {
  // tool_from_eye_left is constant: read it off the chain at any location.
  const kin::Loc any{};
  const kin::Transform tool_from_eye =
      kin::rigid_inverse(head.lab_from_tool(any)) * head.lab_from_eye(any, kin::Side::left);
  eye_from_tool_rotation_ = tool_from_eye.linear().transpose();
  eye_origin_in_tool_ = tool_from_eye.translation();
  right_minus_left_ = g_.right_offset - g_.left_offset;
}

GazeErrors TruthEvaluator::evaluate(const ArmPose& pose, const kin::HeadAngles& m,
                                    const kin::Vec3& target) const {
  // The target in the left EYE frame; the right EYE is the left shifted along x.
  const kin::Vec3 in_tool = pose.lab_from_tool.transpose() * (target - pose.position_lab);
  const kin::Vec3 e_left = eye_from_tool_rotation_ * (in_tool - eye_origin_in_tool_);
  const double ct = std::cos(m.tilt), st = std::sin(m.tilt);
  GazeErrors out;
  for (int side = 0; side < 2; ++side) {
    const double pan = side == 0 ? m.pan_left : m.pan_right;
    const kin::Vec3 e = side == 0 ? e_left : kin::Vec3(e_left.x() - right_minus_left_, e_left.y(), e_left.z());
    // TR259 6: camera = Rot_x(tilt) Trans(0, ALT, 0) Rot_y(pan) Trans(0, 0, AZ) in EYE.
    const double cp = std::cos(pan), sp = std::sin(pan);
    const kin::Vec3 local_axis(sp, 0.0, cp);
    const kin::Vec3 local_origin(g_.az_offset * sp, g_.alt_offset, g_.az_offset * cp);
    auto rot_x = [&](const kin::Vec3& v) {
      return kin::Vec3(v.x(), ct * v.y() - st * v.z(), st * v.y() + ct * v.z());
    };
    const kin::Vec3 axis = rot_x(local_axis);
    const kin::Vec3 d = e - rot_x(local_origin);
    const double along = axis.dot(d);
    const double across = axis.cross(d).norm();
    out.angle_rad[static_cast<std::size_t>(side)] = std::atan2(across, along);
    out.distance_mm[static_cast<std::size_t>(side)] = along >= 0 ? across : d.norm();
  }
  return out;
}

}  // namespace gazed::sim
