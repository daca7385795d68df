#pragma once
// bench_latency's test rig: two pty pairs, a program under test on their slave sides (gazed, or
// the echo baseline), the VAL side fed robotalk C frames of a smooth arm motion, and the motor
// side played by a controller that answers every command at once. docs/performance.md.

#include "gazed/drivers/motor_codec.hpp"
#include "gazed/serial/pty.hpp"
#include "gazed/sim/scenario.hpp"

#include <nlohmann/json.hpp>

#include <sys/types.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

namespace gazed::bench {

/// CLOCK_MONOTONIC in nanoseconds.
std::int64_t monotonic_ns();

/// The motor controller of PROTOCOLS.md, minus its 5 ms execution tick: every command is
/// answered the moment it is read (so the daemon's window of 2 never waits on the controller),
/// A slews at 30 °/s, V moves at the velocity until a limit, P tells the modelled angle.
class PromptController {
 public:
  explicit PromptController(double t_s) : last_s_(t_s) {}
  /// The replies to the commands `bytes` completes, appended to `out`.
  void on_bytes(std::string_view bytes, double t_s, std::string& out);
  std::uint64_t commands() const { return commands_; }

 private:
  void advance(double t_s);
  drivers::MotorCommandDecoder decoder_;
  std::array<double, 3> angle_deg_{};
  std::array<double, 3> velocity_dps_{};
  std::array<std::optional<double>, 3> slew_to_deg_{};
  double last_s_;
  std::uint64_t commands_ = 0;
};

/// One robotalk C line a frame: the TOOL pose of a simulator scenario (default: TR394 7's
/// circle) at t = k / rate, through the drivers' encoder. Four decimals by default (PROTOCOLS.md:
/// "a modified robotalk may send four"): VAL's one decimal at 200 Hz to 1 kHz is 20 to 100 °/s
/// of quantization noise on the differenced orientation, which drives the predictive method
/// out of range; a real VAL at 20 Hz does not meet that.
class FrameSource {
 public:
  FrameSource(const std::string& scenario, double rate_hz, int decimals = 4);
  /// Frame k's bytes ("C 1300.0 -98.0 ...\r\n").
  std::string frame(std::uint64_t k) const;
  /// The frame of the pose at scenario time t_s.
  std::string at(double t_s) const;
  /// The frame of the pose now: scenario time is the time since construction.
  std::string now() const;

 private:
  std::unique_ptr<sim::Scenario> scenario_;
  double rate_hz_;
  int decimals_;
  std::int64_t epoch_ns_;
};

enum class Program : std::uint8_t { gazed, echo };
const char* to_string(Program p);

struct RigOptions {
  Program program = Program::gazed;
  std::string executable;  ///< gazed, or gazed_echo_line
  std::string work_dir;    ///< config, socket, log of this run
  int sched_fifo_priority = 0;  ///< > 0: the program runs SCHED_FIFO (both programs alike)
  std::size_t max_events = 0;   ///< command line starts kept while recording
};

/// The rig for one program. start() opens the ptys and spawns the program; frames go in with
/// send_frame(); the motor thread answers and stamps the first byte of every command line.
class Rig {
 public:
  explicit Rig(RigOptions options);
  ~Rig();
  Rig(const Rig&) = delete;
  Rig& operator=(const Rig&) = delete;

  /// Throws std::runtime_error with the reason.
  void start();
  /// Writes `bytes` to the VAL master in one write(); returns CLOCK_MONOTONIC ns taken right
  /// after that write() returned (t0), and in *before_ns the time right before it. Throws if
  /// the write failed.
  std::int64_t send(std::string_view bytes, std::int64_t* before_ns = nullptr);
  /// The program has produced its first command line (gazed: a V command, i.e. stabilizing;
  /// echo: an echoed C line).
  bool answering() const { return command_lines_.load() > 0; }
  std::uint64_t command_lines() const { return command_lines_.load(); }
  /// CLOCK_MONOTONIC ns of the read that returned the latest command line start / any byte.
  std::int64_t last_command_ns() const { return last_command_ns_.load(); }
  std::int64_t last_read_ns() const { return last_read_ns_.load(); }
  /// Keep the stamps of command line starts from now on (until set_recording(false)).
  void set_recording(bool on) { recording_.store(on); }
  /// The stamps kept (ns); read after stop().
  const std::vector<std::int64_t>& command_starts() const { return starts_; }
  /// gazed only: the status object from its control socket, or nullopt.
  std::optional<nlohmann::json> status() const;
  pid_t pid() const { return pid_; }
  /// Times send() found the pty's input queue full (the program not reading) and waited.
  std::uint64_t write_stalls() const { return write_stalls_; }
  bool alive() const;
  /// SIGTERM, keeps answering until the program exits (2 s, then SIGKILL); the exit status.
  int stop();
  const RigOptions& options() const { return options_; }
  std::string log_path() const { return options_.work_dir + "/" + to_string(options_.program) + ".log"; }

 private:
  void motor_loop();
  void write_config(const std::string& path) const;

  RigOptions options_;
  std::optional<serial::Pty> val_;
  std::optional<serial::Pty> motor_;
  int val_slave_ = -1;
  int motor_slave_ = -1;
  pid_t pid_ = -1;
  std::thread motor_thread_;
  std::atomic<bool> stop_motor_{false};
  std::atomic<bool> recording_{false};
  std::atomic<std::uint64_t> command_lines_{0};
  std::atomic<std::int64_t> last_command_ns_{0};
  std::atomic<std::int64_t> last_read_ns_{0};
  std::vector<std::int64_t> starts_;
  std::uint64_t write_stalls_ = 0;
};

/// CPU time (user + system) of a process so far, seconds, from /proc/PID/stat.
std::optional<double> process_cpu_s(pid_t pid);
/// VmRSS of a process, kB, from /proc/PID/status.
std::optional<long> process_rss_kb(pid_t pid);

/// Sleeps until absolute CLOCK_MONOTONIC times start + k / rate.
class Pacer {
 public:
  explicit Pacer(double rate_hz);
  void wait_next();
  /// Times the pacer woke more than a period late (the slots missed are skipped).
  std::uint64_t late() const { return late_; }
  /// Seconds since the pacer started (the scenario time of a frame sent now).
  double now_s() const;

 private:
  std::int64_t start_ns_;
  double period_ns_;
  std::uint64_t k_ = 0;
  std::uint64_t late_ = 0;
};

}  // namespace gazed::bench
