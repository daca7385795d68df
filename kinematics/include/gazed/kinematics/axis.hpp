#pragma once
// The head's three motor axes: one type for the whole project (control's per-axis arrays, the
// motor codec's letters, the engine, the simulated controller).

#include <array>
#include <cstddef>
#include <cstdint>

namespace gazed::kin {

/// The axes in the order of every per-axis array (PROTOCOLS.md letters T, L, R): the tilt (phi),
/// the left pan (theta_L), the right pan (theta_R), as in HeadAngles.
enum class Axis : std::uint8_t { tilt = 0, left = 1, right = 2 };
inline constexpr std::array<Axis, 3> kAxes{Axis::tilt, Axis::left, Axis::right};
constexpr std::size_t axis_index(Axis a) { return static_cast<std::size_t>(a); }

}  // namespace gazed::kin
