#pragma once
// The Asio shell around the Engine: one event loop for the control path (the lines, the
// engine's deadline timer, signals, the control socket, sd_notify). No blocking call on it.

#include "gazed/config/config.hpp"
#include "gazed/daemon/capture_file.hpp"
#include "gazed/daemon/control_server.hpp"
#include "gazed/daemon/instance.hpp"
#include "gazed/daemon/notify.hpp"
#include "gazed/engine/engine.hpp"
#include "gazed/engine/latency.hpp"
#include "gazed/serial/byte_stream.hpp"
#include "gazed/serial/clock.hpp"

#include <utility>  // before Asio (Boost 1.74 with g++ 12 in C++20)
#include <boost/asio.hpp>

#include <array>
#include <fstream>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace gazed::daemon {

// The engine's vocabulary, as the shell speaks it.
using engine::Engine;
using engine::EngineSetup;
using engine::kValPort;
using engine::LogEvent;
using engine::Phase;
using engine::Port;

struct AppOptions {
  std::string config_path;  ///< re-read on SIGHUP and `reload`
  config::Config config;
  kin::HeadGeometry geometry;
  /// Device paths to use instead of the config's (the embedded simulator's ptys).
  std::optional<std::string> val_device;
  /// [0] alone: the shared line; all three: tilt, left, right (a line per axis).
  std::optional<std::array<std::string, 3>> motor_devices;
  /// `--instance NAME`: its paths replace the plain defaults, on start and on every reload.
  std::optional<Instance> instance;
};

/// `config` with the options' device paths in place of its own (val_device: val.device;
/// motor_devices [0] alone: motors.device, the per-axis lines cleared; all three:
/// motors.tilt/left/right, motors.device cleared). Applied on start and to every reloaded file,
/// so that a reload compares like with like.
config::Config with_device_overrides(const AppOptions& options, config::Config config);

/// The engine's setup as gazed starts it: the calibration file (calibration.path) read, a
/// refused one named in `warning` (offsets 0; the file is left as it is), and `zero`'s saver
/// writing the file (config::save_calibration: atomic; a failure leaves the old file and
/// offsets).
EngineSetup engine_setup(const config::Config& config, const kin::HeadGeometry& geometry,
                         std::string& warning);

/// A callback the shell invokes with every log event (the engine's and its own).
using LogSink = std::function<void(LogEvent::Level, const std::string&)>;

class App {
 public:
  App(boost::asio::io_context& io, AppOptions options, LogSink log);
  ~App();
  App(const App&) = delete;
  App& operator=(const App&) = delete;

  /// Opens the lines (a missing one is retried with backoff) and the control socket; returns an
  /// error message if the socket failed. READY=1 follows as soon as the loop runs.
  std::string start();
  /// The exit status once the loop has ended: 0 after a clean stop, 1 when the engine failed.
  int exit_code() const { return exit_code_; }
  /// SIGTERM/SIGINT (and --duration): S to the motors, then the loop ends.
  void shutdown();
  /// "stabilizing (predictive), 1234 samples, commanded tilt ... °/s": refreshed by the loop
  /// on every flush; safe to read from another thread.
  std::string summary_line() const;

 private:
  /// Status as the control socket shows it.
  nlohmann::json status() const;
  /// SIGHUP: re-read the file; a valid, reloadable one is swapped in, otherwise refused.
  nlohmann::json reload();
  double now_s() const;
  void flush();
  /// Hands the engine's writes to the lines; the number of motor-line writes among them.
  std::size_t write_out();
  /// A control-socket request (parsed by control_json), answered.
  nlohmann::json handle_request(const nlohmann::json& request);
  void log_status_line();
  void schedule();
  void on_timer(const boost::system::error_code& ec);
  void on_stream_event(Port port, const serial::StreamEvent& e);
  void watch_signals();
  void log(LogEvent::Level level, const std::string& message) const;
  void finish();
  /// STATUS= for the engine's phase when it changed (READY=1 with it the first time).
  void notify_phase();
  /// WATCHDOG=1 every half $WATCHDOG_USEC, from the loop (a wedged loop sends none).
  void kick_watchdog(std::chrono::microseconds half);

  boost::asio::io_context& io_;
  AppOptions options_;
  LogSink log_;
  serial::SteadyClock clock_;
  double start_s_ = 0;
  std::unique_ptr<Engine> engine_;
  /// The host's own compute time: a VAL read's completion to the engine's motor bytes handed
  /// to the line, on the steady clock (status "compute_us"; docs/performance.md).
  engine::LatencyHistogram compute_;
  std::vector<std::unique_ptr<serial::ByteStream>> lines_;  ///< index = engine port
  std::unique_ptr<ControlServer> control_;
  Notifier notifier_;
  boost::asio::steady_timer timer_;
  boost::asio::steady_timer watchdog_timer_;
  boost::asio::steady_timer status_timer_;
  boost::asio::steady_timer exit_timer_;
  boost::asio::signal_set signals_;
  std::shared_ptr<serial::ChunkRecorder> recorder_;
  std::unique_ptr<CaptureFile> capture_file_;
  /// The phase STATUS= last described; nullopt before READY.
  std::optional<Phase> notified_phase_;
  control::Method notified_mode_{};
  bool stopping_notified_ = false;
  bool finishing_ = false;
  int exit_code_ = 0;
  std::uint64_t generation_ = 1;
  std::string last_reload_ = "none";
  mutable std::mutex summary_mutex_;
  std::string summary_line_ = "starting";
  double summary_s_ = -1;
  /// The deadline the pending timer wait is set for (kNotArmed: none pending).
  static constexpr double kNotArmed = std::numeric_limits<double>::infinity();
  double armed_s_ = kNotArmed;
};

}  // namespace gazed::daemon
