#pragma once
// The simulated robot on real ptys: a DeviceWorld whose VAL line and motor line are the
// masters of two pty pairs at stable paths (symlinks, docs/serial.md), run in real time on its
// own thread. `gazesim-serve` and gazed's embedded simulator (no devices configured) use it;
// the daemon under test opens the two paths as it would open serial ports.

#include "gazed/serial/pty.hpp"
#include "gazed/sim/device_world.hpp"

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

namespace gazed::sim {

struct PtyServerConfig {
  DeviceWorldConfig world{};
  /// Folder for the device links `val` and `motor` (created if missing).
  std::string dir;
  /// Stop after this many seconds of world time; 0: run until stop().
  double duration_s = 0;
};

class PtyServer {
 public:
  /// Creates the ptys and their links. Throws std::system_error when a pty cannot be made.
  explicit PtyServer(const PtyServerConfig& config);
  ~PtyServer();
  PtyServer(const PtyServer&) = delete;
  PtyServer& operator=(const PtyServer&) = delete;

  const std::string& val_path() const { return val_.link(); }
  const std::string& motor_path() const { return motor_.link(); }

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

 private:
  void loop();
  PtyServerConfig config_;
  serial::PtyDevice val_;
  serial::PtyDevice motor_;
  std::unique_ptr<DeviceWorld> world_;
  mutable std::mutex mutex_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> finished_{false};
};

}  // namespace gazed::sim
