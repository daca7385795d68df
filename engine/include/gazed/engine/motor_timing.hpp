#pragma once
// The motor line's timing as the engine reckons it: how long the motor codec's frames occupy
// the line (drivers/motor_codec counts the bytes; config gives the rate and framing).

#include "gazed/config/config.hpp"
#include "gazed/control/stabilizer.hpp"
#include "gazed/drivers/motor_link.hpp"

#include <array>

namespace gazed::engine {

/// Seconds `bytes` occupy the motor line.
double motor_wire_s(const config::MotorsConfig& motors, double bytes);

/// What the stabilizer is told of the motor line before a step: the backlog of the commands
/// still unanswered on the busiest line, and each axis's next velocity command's wire time,
/// estimated from the velocity last commanded to it (commanded_dps) as the codec frames it.
control::MotorLineTiming motor_line_timing(const drivers::MotorLinks& links,
                                           const std::array<double, 3>& commanded_dps,
                                           const config::MotorsConfig& motors);

/// When a read-back's angle was measured: the controller executed P about one reply's wire
/// time before the reply's LF arrived.
double readback_measured_s(const drivers::MotorLinkReport& report,
                           const config::MotorsConfig& motors);

}  // namespace gazed::engine
