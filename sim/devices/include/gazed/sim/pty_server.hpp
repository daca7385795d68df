#pragma once
// The simulated robot on real ptys: a DeviceWorld whose VAL line and motor line are the
// masters of two pty pairs at stable paths (symlinks, docs/serial.md), run in real time on its
// own thread. `gazesim-serve` and gazed's embedded simulator (no devices configured) use it;
// the daemon under test opens the two paths as it would open serial ports.

#include "gazed/drivers/capture.hpp"
#include "gazed/serial/pty.hpp"
#include "gazed/sim/device_world.hpp"

#include <atomic>
#include <fstream>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace gazed::sim {

struct PtyServerConfig {
  DeviceWorldConfig world{};
  /// Folder for the device links `val` and `motor` (or, with world.motor_per_axis, `motor.T`,
  /// `motor.L`, `motor.R`: the capture port names), created if missing.
  std::string dir;
  /// Stop after this many seconds of world time; 0: run until stop().
  double duration_s = 0;
  /// A gazecap 1 file of what crossed the two lines (PROTOCOLS.md "Captures"), from the
  /// daemon's point of view: rx the bytes written to it, tx those read from it; t = seconds of
  /// world time (since the server started). "": no capture.
  std::string record_path;
  std::vector<drivers::CaptureHeader> record_header;
};

class PtyServer {
 public:
  /// Creates the ptys and their links. Throws std::system_error when a pty cannot be made.
  explicit PtyServer(const PtyServerConfig& config);
  ~PtyServer();
  PtyServer(const PtyServer&) = delete;
  PtyServer& operator=(const PtyServer&) = delete;

  const std::string& val_path() const { return val_.link(); }
  /// Motor line `line`'s link (0: the shared line, or tilt; 1 left, 2 right).
  const std::string& motor_path(std::size_t line = 0) const { return motors_[line]->link(); }
  std::size_t motor_lines() const { return motors_.size(); }

  /// Runs the world on its own thread from now on.
  void start();
  /// Stops the thread (idempotent).
  void stop();
  /// Runs in the calling thread until stop() is called (from another thread or a signal
  /// handler) or duration_s has passed.
  void run();
  bool finished() const { return finished_.load(); }

  /// The ground truth so far (thread-safe snapshot).
  WorldStats summary() const;
  /// The gaze error of each camera at the last truth sample, deg.
  std::array<double, 2> last_error_deg() const;
  double world_time_s() const;
  /// Every change of a commanded velocity so far (DeviceWorldConfig::keep_command_log).
  std::vector<CommandChange> command_log() const;
  /// The first capture error (a failed write of the file), empty if none.
  std::string record_error() const;

 private:
  void loop();
  /// One capture record (the mutex held); the first error stops the capture.
  void record(double t_s, drivers::CapturePort port, drivers::CaptureDirection dir,
              std::string_view bytes);
  PtyServerConfig config_;
  serial::PtyDevice val_;
  std::vector<std::unique_ptr<serial::PtyDevice>> motors_;
  std::unique_ptr<DeviceWorld> world_;
  std::ofstream record_file_;
  std::unique_ptr<drivers::CaptureWriter> recorder_;
  std::string record_error_;
  mutable std::mutex mutex_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> finished_{false};
};

}  // namespace gazed::sim
