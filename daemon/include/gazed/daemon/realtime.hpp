#pragma once
// The process's real-time settings (docs/performance.md "Real time").

#include <string>
#include <vector>

namespace gazed::daemon {

/// Applies realtime.sched_fifo_priority (0 = leave normal scheduling) and
/// realtime.lock_memory. Returns a warning for each request the system refused;
/// the caller logs it and carries on.
std::vector<std::string> apply_realtime(int sched_fifo_priority, bool lock_memory);

}  // namespace gazed::daemon
