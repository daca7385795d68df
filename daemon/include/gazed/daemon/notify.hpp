#pragma once
// systemd's service notification protocol (sd_notify(3), systemd.service(5) "Type=notify"):
// READY, RELOADING, STOPPING, STATUS and WATCHDOG. A no-op outside systemd (no $NOTIFY_SOCKET).
// docs/daemon.md "Under systemd" lists the messages gazed sends and when.

#include <chrono>
#include <optional>
#include <string>

namespace gazed::daemon {

class Notifier {
 public:
  /// Reads $NOTIFY_SOCKET and $WATCHDOG_USEC (and $WATCHDOG_PID) as sd_watchdog_enabled(3) does.
  Notifier();
  /// True when a service manager listens ($NOTIFY_SOCKET set).
  bool active() const { return active_; }
  /// "READY=1\nSTATUS=<status>": start-up done, or a reload finished (accepted or refused).
  void ready(const std::string& status);
  /// "RELOADING=1\nMONOTONIC_USEC=<CLOCK_MONOTONIC now>" (systemd.service(5), Type=notify-reload);
  /// ready() ends the reload.
  void reloading();
  /// "STOPPING=1\nSTATUS=<status>".
  void stopping(const std::string& status);
  /// "STATUS=<status>", only when it differs from the last status sent.
  void status(const std::string& status);
  /// "WATCHDOG=1".
  void watchdog();
  /// The watchdog interval systemd asks for ($WATCHDOG_USEC), if any.
  std::optional<std::chrono::microseconds> watchdog_interval() const { return watchdog_; }
  /// The last STATUS= text (also kept when no manager listens): `gazectl status` shows it.
  const std::string& last_status() const { return last_status_; }
  /// READY=1 has been sent (or would have been, outside systemd).
  bool is_ready() const { return ready_; }

 private:
  void send(const std::string& message);
  bool active_ = false;
  bool ready_ = false;
  std::optional<std::chrono::microseconds> watchdog_;
  std::string last_status_;
};

}  // namespace gazed::daemon
