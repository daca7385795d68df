#include "gazed/daemon/realtime.hpp"

#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>
#include <string>

namespace gazed::daemon {

std::vector<std::string> apply_realtime(int priority, bool lock_memory) {
  std::vector<std::string> warnings;
  if (priority > 0) {
    sched_param param{};
    param.sched_priority = priority;
    if (sched_setscheduler(0, SCHED_FIFO, &param) != 0)
      warnings.push_back("realtime.sched_fifo_priority " + std::to_string(priority) + " refused (" +
                         std::strerror(errno) +
                         "); running with normal scheduling (grant LimitRTPRIO in the unit)");
  }
  if (lock_memory && mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
    warnings.push_back(std::string("realtime.lock_memory refused (") + std::strerror(errno) +
                       "); memory stays pageable (grant LimitMEMLOCK in the unit)");
  return warnings;
}

}  // namespace gazed::daemon
