#pragma once
// The simulated arm's joint angles (issue 13): VAL reports precision points (robotalk `P`
// frames, probocom's answer to `J`) for the same motion it reports as locations. The scenario
// moves TOOL; the joints that put it there come from the configured DH table (arm.*,
// kinematics/puma.hpp) by a damped Newton solve, so that the host's forward kinematics of the
// joints gives the scenario's pose back (to 1e-9 mm) and a P frame differs from the C frame of
// the same instant only by VAL's rounding of the joints.

#include "gazed/kinematics/loc.hpp"
#include "gazed/kinematics/puma.hpp"
#include "gazed/sim/scenario.hpp"

#include <array>
#include <memory>
#include <optional>

namespace gazed::sim {

/// The arm as VAL knows it: its DH table and the TOOL it is set to (head.tool).
struct ArmSetup {
  kin::PumaModel puma = kin::PumaModel::rochester_lab();
  kin::Loc tool = kin::nulltool();  ///< head.tool's default
};

class ArmJoints {
 public:
  /// `reference`: a pose of the motion (its start); its joints are solved from the L-shaped
  /// zero, and every later pose is solved from them (a pure function of the pose: no state).
  ArmJoints(const ArmSetup& arm, const ArmPose& reference);
  /// The joint angles (rad) that put TOOL at `pose`; nullopt where the solve does not
  /// converge (a pose out of reach, a singular wrist): VAL then sends nothing for it.
  std::optional<std::array<double, 6>> joints_rad(const ArmPose& pose) const;
  bool usable() const { return reference_.has_value(); }

 private:
  std::optional<std::array<double, 6>> solve(const ArmPose& pose,
                                             const std::array<double, 6>& start) const;
  ArmSetup arm_;
  std::optional<std::array<double, 6>> reference_;
};

/// The joint-circle scenario (scenario.hpp) of this arm: nullptr when the arm cannot put TOOL
/// at the circle's centre.
std::unique_ptr<Scenario> make_joint_circle(const ArmSetup& arm);

}  // namespace gazed::sim
