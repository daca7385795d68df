#pragma once
// A velocity as the motor line carries it (PROTOCOLS.md "at most three fraction digits"). The
// bytes themselves, their lengths and their times on the line are the motor codec's and the
// host's (drivers/motor_codec, drivers/controller_timing): control is told the times.

namespace gazed::control {

/// Degrees per second rounded to three fraction digits, with no negative zero.
double round_velocity_dps(double velocity_dps);

}  // namespace gazed::control
