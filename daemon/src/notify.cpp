#include "gazed/daemon/notify.hpp"

#include <systemd/sd-daemon.h>

#include <cstdlib>
#include <ctime>

namespace gazed::daemon {

Notifier::Notifier() {
  active_ = std::getenv("NOTIFY_SOCKET") != nullptr;
  std::uint64_t usec = 0;
  if (sd_watchdog_enabled(0, &usec) > 0 && usec > 0)
    watchdog_ = std::chrono::microseconds(static_cast<long long>(usec));
}

void Notifier::send(const std::string& message) {
  if (active_) sd_notify(0, message.c_str());
}

void Notifier::ready(const std::string& s) { send("READY=1\nSTATUS=" + s); }

void Notifier::reloading() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  const long long usec = static_cast<long long>(ts.tv_sec) * 1000000LL + ts.tv_nsec / 1000;
  send("RELOADING=1\nMONOTONIC_USEC=" + std::to_string(usec));
}

void Notifier::stopping(const std::string& s) { send("STOPPING=1\nSTATUS=" + s); }
void Notifier::status(const std::string& s) { send("STATUS=" + s); }
void Notifier::watchdog() { send("WATCHDOG=1"); }

}  // namespace gazed::daemon
