#pragma once
// What VAL's rounding of a precision point's joints costs at the gaze (issue 13; docs/
// kinematics.md "Precision points"). VAL prints each joint angle to one decimal: a P frame's
// joints are off by up to half a step each, and two successive frames' errors differ by up to a
// whole step per joint. Through the arm's Jacobian that is a pose change the residual gate
// (sample_gate.hpp) must not take for a lie.

#include "gazed/kinematics/loc.hpp"
#include "gazed/kinematics/puma.hpp"

#include <array>

namespace gazed::control {

/// The most the rounding of the joints `joints_rad` to steps of `step_deg` can move the
/// residual gate's gaze measure (gaze_deg: position over `lever_mm` plus turn) from one frame
/// to the next, deg: the sum over the joints of what a whole step of each moves TOOL (the
/// arm's Jacobian column by column, evaluated by the forward kinematics itself). 0 for a step
/// of 0 or a non-finite pose.
double joint_rounding_gaze_deg(const kin::PumaModel& arm, const kin::Loc& tool,
                               const std::array<double, 6>& joints_rad, double step_deg,
                               double lever_mm);

}  // namespace gazed::control
