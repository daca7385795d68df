#include "gazed/control/gaze_rate.hpp"

namespace gazed::control {

AxisArray aim_rate(const kin::AimJacobian& jacobian, const kin::Vec3& p, const kin::Vec3& v,
                   const kin::Vec3& w, const kin::Vec3& l, const kin::Vec3& l_dot) {
  const kin::Vec3 relative = v + w.cross(l - p) - l_dot;
  const kin::Vec3 rate = jacobian.leftCols<3>() * relative;
  return {rate.x(), rate.y(), rate.z()};
}

kin::Loc loc_from_pose(const kin::Vec3& position_lab, const kin::Mat3& lab_from_tool) {
  kin::Transform t = kin::Transform::Identity();
  t.linear() = lab_from_tool;
  t.translation() = position_lab;
  return kin::loc_from_lab_from_tool(t);
}

}  // namespace gazed::control
