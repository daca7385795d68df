#pragma once
// What the engine tells the operator: log events, collected by every part and handed to the
// shell (which logs them) by Engine::take_events().

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace gazed::engine {

struct LogEvent {
  enum class Level : std::uint8_t { debug, info, warn, error };
  Level level = Level::info;
  std::string message;
};

/// The events of the engine's parts, in order, and the last warning or error (status's
/// last_error).
class EventLog {
 public:
  void log(LogEvent::Level level, std::string message) {
    if (level == LogEvent::Level::error || level == LogEvent::Level::warn) last_error_ = message;
    events_.push_back(LogEvent{level, std::move(message)});
  }
  void info(std::string message) { log(LogEvent::Level::info, std::move(message)); }
  void warn(std::string message) { log(LogEvent::Level::warn, std::move(message)); }
  void error(std::string message) { log(LogEvent::Level::error, std::move(message)); }

  std::vector<LogEvent> take() { return std::exchange(events_, {}); }
  const std::string& last_error() const { return last_error_; }

 private:
  std::vector<LogEvent> events_;
  std::string last_error_;
};

}  // namespace gazed::engine
