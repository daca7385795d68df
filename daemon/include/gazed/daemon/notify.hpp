#pragma once
// systemd's service notification protocol (sd_notify(3)): READY, RELOADING, STOPPING, STATUS
// and WATCHDOG. A no-op outside systemd (no $NOTIFY_SOCKET).

#include <chrono>
#include <optional>
#include <string>

namespace gazed::daemon {

class Notifier {
 public:
  Notifier();
  /// True when a service manager listens ($NOTIFY_SOCKET set).
  bool active() const { return active_; }
  void ready(const std::string& status);
  /// RELOADING=1 with MONOTONIC_USEC, as Type=notify-reload expects; READY=1 ends it.
  void reloading();
  void stopping(const std::string& status);
  void status(const std::string& status);
  void watchdog();
  /// The watchdog interval systemd asks for ($WATCHDOG_USEC), if any.
  std::optional<std::chrono::microseconds> watchdog_interval() const { return watchdog_; }

 private:
  void send(const std::string& message);
  bool active_ = false;
  std::optional<std::chrono::microseconds> watchdog_;
};

}  // namespace gazed::daemon
