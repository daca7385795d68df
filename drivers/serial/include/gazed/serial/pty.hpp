#pragma once
// Pseudo-terminals standing in for serial devices, at a stable path.
//
// A pty's slave (/dev/pts/N) behaves like a serial port for the program that opens it; the
// master is the device's side. Closing the master hangs the slave up (its reads return end of
// file, or fail with EIO on some kernels) and the /dev/pts/N node disappears: that is a device
// unplugged. A new pty gets a new (or a recycled)
// number, so the device is "plugged back in" at a stable path by pointing a symlink we control
// (e.g. /run/gazesim/val -> /dev/pts/7) at the new slave. The line under test, the daemon and
// `gazesim serve` open the symlink's path. docs/serial.md "Ptys and the symlink convention".

#include <optional>
#include <string>
#include <system_error>

namespace gazed::serial {

/// An open pty pair: owns the master descriptor; the slave is left closed for the line to open
/// by path. Movable, not copyable.
class Pty {
 public:
  /// A new pair (openpty()): the master non-blocking and close-on-exec. Throws std::system_error.
  static Pty open();

  Pty(Pty&& other) noexcept;
  Pty& operator=(Pty&& other) noexcept;
  Pty(const Pty&) = delete;
  Pty& operator=(const Pty&) = delete;
  ~Pty();

  /// -1 once closed or released.
  int master_fd() const { return master_; }
  /// "/dev/pts/N"; still the name after the master is closed, but the node is gone then.
  const std::string& slave_path() const { return slave_path_; }
  /// Closes the master: the slave is hung up (end of file or EIO), its node removed.
  void close_master();

 private:
  Pty(int master, std::string slave_path) : master_(master), slave_path_(std::move(slave_path)) {}
  int master_ = -1;
  std::string slave_path_;
};

/// Points `link` at `target`, atomically replacing whatever `link` was (a new symlink under a
/// temporary name beside it, then rename()); an opener sees the old target or the new one.
std::error_code replace_symlink(const std::string& target, const std::string& link);

/// A device at a stable path: a symlink `link` to the slave of the current pty, if one is
/// plugged in. The daemon's tests and `gazesim serve` hand `link` to the line under test.
class PtyDevice {
 public:
  /// Does not create the link yet: call plug(). Throws std::invalid_argument for an empty path.
  explicit PtyDevice(std::string link);
  PtyDevice(const PtyDevice&) = delete;
  PtyDevice& operator=(const PtyDevice&) = delete;
  /// Removes the link and closes the master.
  ~PtyDevice();

  const std::string& link() const { return link_; }
  /// Plugs a device in: a new pty, the link pointed at its slave. A device already plugged in
  /// is unplugged first (its master closed). Throws std::system_error.
  void plug();
  /// Unplugs the device: removes the link, then closes the master (the line reading the slave
  /// reads end of file or EIO). Reopening the link fails (ENOENT) until the next plug(). The
  /// link is removed rather than left dangling because /dev/pts numbers are recycled: a stale
  /// link would lead to the next pty any process opens.
  void unplug();
  bool plugged() const { return pty_.has_value() && pty_->master_fd() >= 0; }
  /// The current master; -1 when unplugged.
  int master_fd() const { return pty_ ? pty_->master_fd() : -1; }
  /// The slave the link points at now (empty when never plugged).
  std::string slave_path() const { return pty_ ? pty_->slave_path() : std::string(); }

 private:
  std::string link_;
  std::optional<Pty> pty_;
};

}  // namespace gazed::serial
