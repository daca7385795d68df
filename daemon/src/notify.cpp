#include "gazed/daemon/notify.hpp"

#include <systemd/sd-daemon.h>

#include <cstdlib>
#include <ctime>

namespace gazed::daemon {

Notifier::Notifier() {
  const char* socket = std::getenv("NOTIFY_SOCKET");
  active_ = socket != nullptr && *socket != '\0';
  std::uint64_t usec = 0;
  // sd_watchdog_enabled(3): > 0 when $WATCHDOG_USEC is set (and $WATCHDOG_PID, if set, is us).
  if (sd_watchdog_enabled(0, &usec) > 0 && usec > 0)
    watchdog_ = std::chrono::microseconds(static_cast<long long>(usec));
}

void Notifier::send(const std::string& message) {
  if (active_) sd_notify(0, message.c_str());
}

void Notifier::ready(const std::string& s) {
  ready_ = true;
  last_status_ = s;
  send("READY=1\nSTATUS=" + s);
}

void Notifier::reloading() {
  // sd_notify(3): MONOTONIC_USEC is CLOCK_MONOTONIC in microseconds, taken when reloading starts.
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  const long long usec = static_cast<long long>(ts.tv_sec) * 1000000LL + ts.tv_nsec / 1000;
  send("RELOADING=1\nMONOTONIC_USEC=" + std::to_string(usec));
}

void Notifier::stopping(const std::string& s) {
  last_status_ = s;
  send("STOPPING=1\nSTATUS=" + s);
}

void Notifier::status(const std::string& s) {
  if (s == last_status_) return;
  last_status_ = s;
  send("STATUS=" + s);
}

void Notifier::watchdog() { send("WATCHDOG=1"); }

}  // namespace gazed::daemon
