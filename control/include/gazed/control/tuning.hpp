#pragma once
// The predictive method's tuned parameters: the one place they are set. How they were chosen,
// and the simulator runs that justify them, are in docs/stabilization.md "Tuning".

#include "gazed/control/estimator.hpp"

namespace gazed::control {

struct PredictiveTuning {
  /// Alpha-beta-gamma gains of the pose filter, position and orientation (estimator.hpp).
  /// Positions come rounded to 0.1 mm (0.007° at the TR394 7 target distance): a light filter.
  AbgGains position{AbgGains::fading_memory(0.3)};
  /// O, A, T come rounded to 0.1°, straight into the gaze and amplified by the prediction: a
  /// heavier one.
  AbgGains rotation{AbgGains::fading_memory(0.5)};
  /// Feedback on the angle error (aim at the predicted pose minus the motor's angle), 1/s: the
  /// commanded rate is the feed-forward rate plus this times the error.
  double feedback_gain_per_s = 10.0;
  /// Share of a read-back's disagreement with the dead-reckoned angle that is taken at once.
  double readback_gain = 1.0;
  /// A velocity command every n samples.
  int send_every = 1;
  bool operator==(const PredictiveTuning&) const = default;
};

inline const PredictiveTuning kPredictiveTuning{};

}  // namespace gazed::control
