#pragma once
// The motor line's timing as the engine reckons it: when each axis's next command would run at
// the controller, from the motor links' model of the window, the line and the controller's
// ticks (drivers/controller_timing.hpp), with each command framed by the motor codec.

#include "gazed/config/config.hpp"
#include "gazed/control/stabilizer.hpp"
#include "gazed/drivers/motor_link.hpp"

#include <array>

namespace gazed::engine {

/// What the stabilizer is told of the motor line before a step at now_s: when a velocity
/// command of each axis handed over now would run, each estimated by the velocity last
/// commanded to it (commanded_dps) as the codec frames it.
control::MotorLineTiming motor_line_timing(const drivers::MotorLinks& links, double now_s,
                                           const std::array<double, 3>& commanded_dps);

}  // namespace gazed::engine
