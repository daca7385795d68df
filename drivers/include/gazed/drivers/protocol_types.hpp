#pragma once
// Typed frames of the three serial links of shared/PROTOCOLS.md. The codecs (bytes <-> these)
// live beside this header; the simulator and the daemon speak these types.

#include "gazed/kinematics/axis.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

namespace gazed::drivers {

// ---------------------------------------------------------------------------------------------
// VAL side: robotalk (pushed) and probocom (polled)

/// What a VAL line carries: a compound transformation (X, Y, Z mm, O, A, T deg) or a precision
/// point (six joint angles, deg). Values exactly as on the wire, in VAL's units.
struct ValSample {
  enum class Kind : std::uint8_t { compound, precision };
  Kind kind = Kind::compound;
  std::array<double, 6> values{};
};

/// Host-to-VAL probocom requests (PROTOCOLS.md "probocom").
enum class ProbocomRequest : std::uint8_t {
  location,  ///< "L\r": answered by "L <X> <Y> <Z> <O> <A> <T>\r\n", integers
  joints,    ///< "J\r": answered by "J <J1> ... <J6>\r\n", integer degrees
};

// ---------------------------------------------------------------------------------------------
// Motor controller (PROTOCOLS.md "Motor controller")

/// The head's axes (kinematics/axis.hpp: one type everywhere) and their letters on the wire:
/// T tilt (phi), L left pan (theta_L), R right pan (theta_R).
using kin::Axis;
using kin::axis_index;
using kin::kAxes;
constexpr char axis_letter(Axis a) { return a == Axis::tilt ? 'T' : a == Axis::left ? 'L' : 'R'; }

/// The axes one controller drives: all three on one line (the default topology), or a single
/// axis when each axis has its own controller on its own line (PROTOCOLS.md "Motor controller").
class AxisSet {
 public:
  constexpr AxisSet() = default;
  static constexpr AxisSet all() { return AxisSet(0b111); }
  static constexpr AxisSet only(Axis a) { return AxisSet(static_cast<std::uint8_t>(1U << axis_index(a))); }
  constexpr bool contains(Axis a) const { return ((bits_ >> axis_index(a)) & 1U) != 0; }
  constexpr bool empty() const { return bits_ == 0; }
  constexpr bool operator==(const AxisSet&) const = default;

 private:
  constexpr explicit AxisSet(std::uint8_t bits) : bits_(bits) {}
  std::uint8_t bits_ = 0;
};

/// Host-to-controller commands. Values in degrees and degrees per second, at most three
/// fraction digits on the wire.
struct MotorCommand {
  enum class Kind : std::uint8_t {
    velocity,  ///< "V<axis> <deg/s>\r"
    slew,      ///< "A<axis> <deg>\r"
    position,  ///< "P<axis>\r"
    stop,      ///< "S\r": all axes to velocity 0, clears a fault
    query,     ///< "Q\r"
  };
  Kind kind = Kind::stop;
  Axis axis = Axis::tilt;  ///< velocity, slew, position
  double value = 0;        ///< velocity (deg/s) or slew target (deg)
};

/// Controller-to-host replies.
struct MotorReply {
  enum class Kind : std::uint8_t {
    ack,              ///< "K\r\n"
    position,         ///< "P<axis> <deg>\r\n"
    state,            ///< "Q <OK|FAULT> <free>\r\n"
    error_syntax,     ///< "E1\r\n"
    error_range,      ///< "E2\r\n"
    error_fault,      ///< "E3\r\n"
  };
  Kind kind = Kind::ack;
  Axis axis = Axis::tilt;  ///< position
  double value = 0;        ///< position (deg)
  bool fault = false;      ///< state
  int free_slots = 0;      ///< state: free places in the input buffer
};

/// The controller's buffer (PROTOCOLS.md): 8 commands, one executed every 5 ms.
inline constexpr int kMotorBufferSize = 8;
inline constexpr double kMotorCommandPeriodS = 0.005;

}  // namespace gazed::drivers
