#include "gazed/control/gaze_rate.hpp"

namespace gazed::control {

AxisArray aim_rate(const kin::AimJacobian& jacobian, const kin::Vec3& p, const kin::Vec3& v,
                   const kin::Vec3& w, const kin::Vec3& l, const kin::Vec3& l_dot) {
  const kin::Vec3 relative = v + w.cross(l - p) - l_dot;
  const kin::Vec3 rate = jacobian.leftCols<3>() * relative;
  return {rate.x(), rate.y(), rate.z()};
}

namespace {
/// TOOL's orientation at the location (0, 0, 0, 0, 0, 0): Rot_z(-90) Rot_y(90).
const kin::Mat3& reference_rotation() {
  static const kin::Mat3 c = kin::lab_from_tool_rotation(0.0, 0.0, 0.0);
  return c;
}
}  // namespace

kin::AimResult aim_at_pose(const kin::HeadModel& head, const kin::Vec3& p, const kin::Mat3& r,
                           const kin::Vec3& l) {
  return head.aim(kin::Loc{}, reference_rotation() * (r.transpose() * (l - p)));
}

AimAndRate aim_and_rate_at_pose(const kin::HeadModel& head, const kin::Vec3& p, const kin::Mat3& r,
                                const kin::Vec3& v, const kin::Vec3& w, const kin::Vec3& l,
                                const kin::Vec3& l_dot) {
  const kin::Mat3& c = reference_rotation();
  const kin::Vec3 u = r.transpose() * (l - p);
  const kin::AimWithJacobian aj = head.aim_and_jacobian(kin::Loc{}, c * u);
  AimAndRate out;
  out.status = aj.aim.status;
  out.aim = to_array(aj.aim.angles);
  const kin::Vec3 relative_in_reference = c * (r.transpose() * (v + w.cross(l - p) - l_dot));
  const kin::Vec3 rate = aj.jacobian.leftCols<3>() * relative_in_reference;
  out.rate = {rate.x(), rate.y(), rate.z()};
  return out;
}

kin::Loc loc_from_pose(const kin::Vec3& position_lab, const kin::Mat3& lab_from_tool) {
  kin::Transform t = kin::Transform::Identity();
  t.linear() = lab_from_tool;
  t.translation() = position_lab;
  return kin::loc_from_lab_from_tool(t);
}

}  // namespace gazed::control
