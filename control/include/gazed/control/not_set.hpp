#pragma once
// What a tunable field of control's configuration structs holds until it is set. control/
// writes no tunable value of its own: gazed's values come from config's parameter table
// (config/src/params.cpp), through the engine's binding (engine::stabilizer_config). A
// field left unset is refused by the check of the struct that holds it, which names the field.

#include <limits>

namespace gazed::control {

/// A number not set: NaN, which every check refuses (they require finite values).
inline constexpr double kNotSet = std::numeric_limits<double>::quiet_NaN();

}  // namespace gazed::control
