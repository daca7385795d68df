#pragma once
// The engine's lines and what it hands out for them.

#include <cstddef>
#include <string>

namespace gazed::engine {

/// The engine's lines: 0 is VAL, 1..3 the motor controller line(s).
using Port = std::size_t;
inline constexpr Port kValPort = 0;
inline constexpr Port kMaxPorts = 4;

/// Bytes for the shell to write to a line.
struct Write {
  Port port = kValPort;
  std::string bytes;
};

}  // namespace gazed::engine
