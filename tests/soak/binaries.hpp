#pragma once
// The binaries the soak, abuse and disk-full tests run, for harness.hpp (before it is
// included), and a helper of their log checks.
#include <cstdlib>
#include <string>

namespace gazed::soak {
/// The binary `name` from the folder GAZED_SOAK_BIN when set (scripts/soak copies the three
/// there, so that a rebuild during an hour's run does not change them), else the build's.
inline std::string binary(const char* name, const char* built) {
  const char* dir = std::getenv("GAZED_SOAK_BIN");
  return dir != nullptr && *dir != 0 ? std::string(dir) + "/" + name : std::string(built);
}
/// How many times `what` occurs in `text` (a log's messages).
inline std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}
}  // namespace gazed::soak
#define GAZED_E2E_GAZED gazed::soak::binary("gazed", GAZED_SOAK_GAZED)
#define GAZED_E2E_SIM gazed::soak::binary("gazesim-serve", GAZED_SOAK_SIM)
#define GAZED_E2E_GAZECTL gazed::soak::binary("gazectl", GAZED_SOAK_GAZECTL)
