#pragma once
// Ground truth: for each camera, the angle between its optic axis (true pose, true motor
// angles) and the line from the camera to the target, and the target's distance from that axis
// (mm at the target). The same quantities as kin::HeadModel::optic_axis_error and
// optic_axis_distance, computed with the constant part of the chain folded once (tests check
// they agree).

#include "gazed/kinematics/head.hpp"
#include "gazed/sim/scenario.hpp"

#include <array>

namespace gazed::sim {

struct GazeErrors {
  std::array<double, 2> angle_rad{};    ///< left, right
  std::array<double, 2> distance_mm{};  ///< left, right
};

class TruthEvaluator {
 public:
  explicit TruthEvaluator(const kin::HeadModel& head);
  GazeErrors evaluate(const ArmPose& pose, const kin::HeadAngles& motors,
                      const kin::Vec3& target_lab) const;

 private:
  kin::HeadGeometry g_;
  kin::Mat3 eye_from_tool_rotation_;
  kin::Vec3 eye_origin_in_tool_;
  double right_minus_left_;
};

}  // namespace gazed::sim
