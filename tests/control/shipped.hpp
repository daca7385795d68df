#pragma once
// What gazed ships: the stabilizer's configuration from config's parameter table through the
// engine's binding. control/'s structs carry no tunable values (not_set.hpp), so a test either
// starts from this or sets every field it needs.

#include "gazed/config/config.hpp"
#include "gazed/control/stabilizer.hpp"
#include "gazed/engine/config_binding.hpp"

namespace gazed::control::test {

inline StabilizerConfig shipped_config() { return engine::stabilizer_config(config::defaults()); }

}  // namespace gazed::control::test
