#pragma once
// The binaries the soak, abuse and disk-full tests run, for harness.hpp (before it is
// included).
#include <cstdlib>
#include <string>

namespace gazed::soak {
/// The binary `name` from the folder GAZED_SOAK_BIN when set (scripts/soak copies the three
/// there, so that a rebuild during an hour's run does not change them), else the build's.
inline std::string binary(const char* name, const char* built) {
  const char* dir = std::getenv("GAZED_SOAK_BIN");
  return dir != nullptr && *dir != 0 ? std::string(dir) + "/" + name : std::string(built);
}
}  // namespace gazed::soak
#define GAZED_E2E_GAZED gazed::soak::binary("gazed", GAZED_SOAK_GAZED)
#define GAZED_E2E_SIM gazed::soak::binary("gazesim-serve", GAZED_SOAK_SIM)
#define GAZED_E2E_GAZECTL gazed::soak::binary("gazectl", GAZED_SOAK_GAZECTL)
