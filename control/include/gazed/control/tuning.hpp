#pragma once
// The predictive method's parameters (stabilizer.hpp, docs/stabilization.md "predictive"). The
// struct carries no values: what gazed ships is stabilization.predictive.* of config's parameter
// table (docs/config.md "Predictive parameters"; today the fading-memory gains of theta 0.6 for
// both filters, feedback 10/s, read-back gain 1, a command every sample).

#include "gazed/control/estimator.hpp"
#include "gazed/control/not_set.hpp"

namespace gazed::control {

struct PredictiveTuning {
  /// Alpha-beta-gamma gains of the pose filter on the LAB position of TOOL (estimator.hpp).
  AbgGains position;
  /// The same on the orientation (the residual taken as a rotation vector).
  AbgGains rotation;
  /// The second, faster filter for changes of motion, and its score's memory (estimator.hpp).
  ManeuverGains maneuver;
  /// Feedback on the angle error (aim at the predicted pose minus the motor's angle), 1/s: the
  /// commanded rate is the feed-forward rate plus this times the error.
  double feedback_gain_per_s = kNotSet;
  /// Share of a read-back's disagreement with the dead-reckoned angle that is taken at once.
  double readback_gain = kNotSet;
  /// A velocity command every n samples (0: not set).
  int send_every = 0;
  bool operator==(const PredictiveTuning&) const = default;
};

}  // namespace gazed::control
