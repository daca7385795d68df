#pragma once
// Timing facts of the serial lines the controller must reckon with (PROTOCOLS.md): how long a
// frame occupies the wire, and how many bytes a velocity command is. Pure arithmetic: the
// codecs in drivers/ produce the bytes themselves.

namespace gazed::control {

/// Seconds a frame of `bytes` takes at `baud` with `bits_per_byte` bits a byte (start, data,
/// parity, stop: 10 for 8N1).
constexpr double wire_time_s(double bytes, double baud, double bits_per_byte = 10.0) {
  return bytes * bits_per_byte / baud;
}

/// A velocity as the wire carries it: degrees per second rounded to three fraction digits
/// (PROTOCOLS.md "at most three fraction digits"), with no negative zero.
double round_velocity_dps(double velocity_dps);

/// Bytes of `V<axis> <value>\r` with the value printed to three fraction digits, e.g.
/// `VL -5.730\r` is 10 bytes. Precondition: velocity_dps finite, already rounded.
int velocity_command_bytes(double velocity_dps);

}  // namespace gazed::control
