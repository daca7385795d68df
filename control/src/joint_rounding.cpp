#include "gazed/control/joint_rounding.hpp"

#include "gazed/control/estimator.hpp"
#include "gazed/control/sample_gate.hpp"

#include <cmath>

namespace gazed::control {

double joint_rounding_gaze_deg(const kin::PumaModel& arm, const kin::Loc& tool,
                               const std::array<double, 6>& joints_rad, double step_deg,
                               double lever_mm) {
  if (!(step_deg > 0)) return 0.0;
  const kin::Loc base = arm.loc_from_joints(joints_rad, tool);
  if (!base.all_finite()) return 0.0;
  // The base pose as the "prediction" the stepped poses are residuals of.
  PoseEstimate at;
  const kin::Transform t = kin::lab_from_tool(base);
  at.position_lab = t.translation();
  at.lab_from_tool = t.linear();
  double sum = 0;
  for (std::size_t i = 0; i < 6; ++i) {
    std::array<double, 6> q = joints_rad;
    q[i] += kin::deg_to_rad(step_deg);
    const kin::Loc stepped = arm.loc_from_joints(q, tool);
    if (stepped.all_finite()) sum += gaze_deg(pose_residual(at, stepped), lever_mm);
  }
  return std::isfinite(sum) ? sum : 0.0;
}

}  // namespace gazed::control
