#pragma once
// The predictive method's tuned parameters: the one place they are set. How they were chosen,
// and the simulator runs that justify them, are in docs/stabilization.md "Tuning".

#include "gazed/control/estimator.hpp"

namespace gazed::control {

struct PredictiveTuning {
  /// Alpha-beta-gamma gains of the pose filter, position and orientation (estimator.hpp).
  AbgGains position{AbgGains::fading_memory(0.3)};
  AbgGains rotation{AbgGains::fading_memory(0.3)};
  /// Feedback on the angle error (aim at the predicted pose minus the motor's angle), 1/s: the
  /// commanded rate is the feed-forward rate plus this times the error.
  double feedback_gain_per_s = 10.0;
  /// Share of a read-back's disagreement with the dead-reckoned angle that is taken at once.
  double readback_gain = 1.0;
};

inline const PredictiveTuning kPredictiveTuning{};

}  // namespace gazed::control
