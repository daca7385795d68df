// The systemd lifecycle of gazed (sd_notify(3), systemd.service(5) Type=notify), against a fake
// service manager: a datagram socket the test binds and names in $NOTIFY_SOCKET. The App runs
// in process on its own loop thread; signals are raised as systemd sends them (SIGHUP for
// ExecReload, SIGTERM for stop). docs/daemon.md "Under systemd" is the list checked here.
#include "gazed/config/head_file.hpp"
#include "gazed/config/load.hpp"
#include "gazed/daemon/app.hpp"
#include "gazed/sim/pty_server.hpp"
#include "gazed/sim/world_config.hpp"
#include "notify_listener.hpp"

#include <gtest/gtest.h>

#include <signal.h>
#include <time.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

namespace gazed::service_test {
namespace {

namespace fs = std::filesystem;

long long monotonic_usec() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<long long>(ts.tv_sec) * 1000000LL + ts.tv_nsec / 1000;
}

/// The STATUS= texts docs/daemon.md "Under systemd" lists, written out here (not taken from
/// the daemon).
const std::string kStarting = "starting: waiting for VAL samples and the motor controller";
const std::string kAiming = "aiming: slewing the cameras onto the target";
const std::string kStabilizing = "stabilizing (predictive)";
const std::string kStopping = "stopping: S to the motors";

class Lifecycle : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("gazed-life-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    listener_ = std::make_unique<NotifyListener>((dir_ / "notify").string());
    ::setenv("NOTIFY_SOCKET", listener_->path().c_str(), 1);
    ::unsetenv("WATCHDOG_USEC");
    ::unsetenv("WATCHDOG_PID");
  }
  void TearDown() override {
    if (thread_.joinable()) {
      boost::asio::post(io_, [this] { io_.stop(); });
      thread_.join();
    }
    app_.reset();
    sim_.reset();
    ::unsetenv("NOTIFY_SOCKET");
    ::unsetenv("WATCHDOG_USEC");
    if (!HasFailure())
      fs::remove_all(dir_);
    else
      std::fprintf(stderr, "lifecycle: outputs kept in %s\n", dir_.c_str());
  }

  std::string base_yaml() const {
    return "control:\n  socket: " + (dir_ / "gazed.sock").string() +
           "\ncalibration:\n  path: " + (dir_ / "calibration.yaml").string() +
           "\nlog:\n  status_interval_s: 0\n";
  }
  void write_config(const std::string& yaml) const {
    std::ofstream(dir_ / "gazed.yaml", std::ios::trunc) << yaml;
  }

  /// The App on the config file, on the simulator's ptys (with_sim) or on devices that do not
  /// exist (retried in the background), its loop on a thread.
  void start(bool with_sim) {
    write_config(base_yaml());
    const auto loaded = config::load_config_file((dir_ / "gazed.yaml").string());
    ASSERT_TRUE(loaded.ok()) << ::testing::PrintToString(loaded.messages());
    const auto geometry = config::resolve_head_profile(loaded.config->head.profile);
    ASSERT_TRUE(geometry.ok());
    daemon::AppOptions o;
    o.config_path = (dir_ / "gazed.yaml").string();
    o.config = *loaded.config;
    o.geometry = *geometry.geometry;
    if (with_sim) {
      sim::PtyServerConfig sc;
      sc.dir = (dir_ / "dev").string();
      sc.world = sim::world_config(*loaded.config, *geometry.geometry);
      sim_ = std::make_unique<sim::PtyServer>(sc);
      sim_->start();
      o.val_device = sim_->val_path();
      o.motor_devices = std::array<std::string, 3>{sim_->motor_path(), "", ""};
    } else {
      o.val_device = (dir_ / "no-such-val").string();
      o.motor_devices = std::array<std::string, 3>{(dir_ / "no-such-motor").string(), "", ""};
    }
    app_ = std::make_unique<daemon::App>(io_, o,
                                         [this](engine::LogEvent::Level, const std::string& m) {
                                           std::lock_guard lock(log_mutex_);
                                           log_ += m + "\n";
                                         });
    ASSERT_EQ(app_->start(), "");
    thread_ = std::thread([this] {
      io_.run();
      loop_ended_ = true;
    });
  }
  std::string log() {
    std::lock_guard lock(log_mutex_);
    return log_;
  }
  /// The next message other than WATCHDOG=1, "" if none came within timeout_s.
  std::string next(double timeout_s = 5.0) {
    const auto m = listener_->next_non_watchdog(timeout_s);
    return m ? m->text : "";
  }
  /// A SIGHUP (systemctl reload: ExecReload=kill -HUP) and the RELOADING=1 it must answer with
  /// at once: its MONOTONIC_USEC lies between the signal and the message's arrival.
  void expect_reloading_after_sighup() {
    const long long before = monotonic_usec();
    ::raise(SIGHUP);
    const std::string m = next(2.0);
    const long long after = monotonic_usec();
    const std::string prefix = "RELOADING=1\nMONOTONIC_USEC=";
    ASSERT_EQ(m.substr(0, prefix.size()), prefix) << m;
    const long long usec = std::stoll(m.substr(prefix.size()));
    EXPECT_GE(usec, before);
    EXPECT_LE(usec, after);
    EXPECT_EQ(m, prefix + std::to_string(usec)) << "nothing after the number";
  }

  fs::path dir_;
  std::unique_ptr<NotifyListener> listener_;
  boost::asio::io_context io_;
  std::unique_ptr<sim::PtyServer> sim_;
  std::unique_ptr<daemon::App> app_;
  std::thread thread_;
  std::atomic<bool> loop_ended_{false};
  std::mutex log_mutex_;
  std::string log_;
};

TEST_F(Lifecycle, StartReloadRefusedReloadAndSigtermSendTheDocumentedMessages) {
  start(true);
  // Start: READY=1 as soon as the loop runs (config loaded, lines opening), not when the head is
  // on target; the phases after it go in STATUS=.
  EXPECT_EQ(next(2.0), "READY=1\nSTATUS=" + kStarting);
  EXPECT_EQ(next(5.0), "STATUS=" + kAiming);
  EXPECT_EQ(next(15.0), "STATUS=" + kStabilizing) << log();

  // An accepted reload (a reloadable key changed): RELOADING=1, then READY=1.
  write_config(base_yaml() + "stabilization:\n  pid:\n    tilt: {kp: 1.6}\n");
  expect_reloading_after_sighup();
  EXPECT_EQ(next(2.0), "READY=1\nSTATUS=" + kStabilizing + " (reloaded)");

  // A refused reload (the file is invalid): still RELOADING=1 and READY=1, the old file kept.
  write_config(base_yaml() + "stabilization:\n  window: 0\n");
  expect_reloading_after_sighup();
  EXPECT_EQ(next(2.0),
            "READY=1\nSTATUS=" + kStabilizing + " (reload refused, old configuration kept)");
  // Refused for a restart-only key: the same pair.
  write_config(base_yaml() + "val:\n  baud: 19200\n");
  expect_reloading_after_sighup();
  EXPECT_EQ(next(2.0),
            "READY=1\nSTATUS=" + kStabilizing + " (reload refused, old configuration kept)");

  // SIGTERM: STOPPING=1 as the motors are being stopped, then the loop ends; nothing after.
  ::raise(SIGTERM);
  EXPECT_EQ(next(2.0), "STOPPING=1\nSTATUS=" + kStopping);
  for (int i = 0; i < 300 && !loop_ended_; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_TRUE(loop_ended_) << "the loop ends within 3 s of SIGTERM";
  EXPECT_EQ(next(0.3), "") << "no message after STOPPING=1";
  EXPECT_EQ(app_->exit_code(), 0);
}

TEST_F(Lifecycle, ReadyWithTheDevicesMissingAndWatchdogPingsStopWhileTheLoopIsBlocked) {
  ::setenv("WATCHDOG_USEC", "200000", 1);  // systemd's WatchdogSec=200ms: a ping every 100 ms
  start(false);
  // READY even though neither line exists: they are retried with backoff in the background.
  EXPECT_EQ(next(2.0), "READY=1\nSTATUS=" + kStarting);
  EXPECT_NE(log().find("retrying in the background"), std::string::npos) << log();

  // The interval: half of WATCHDOG_USEC.
  const auto before = listener_->collect(1.0);
  std::vector<Clock::time_point> pings;
  for (const auto& m : before) {
    EXPECT_EQ(m.text, "WATCHDOG=1");
    pings.push_back(m.at);
  }
  ASSERT_GE(pings.size(), 8u) << "about 10 pings in 1 s";
  EXPECT_LE(pings.size(), 11u);
  for (std::size_t i = 1; i < pings.size(); ++i) {
    const double ms = std::chrono::duration<double, std::milli>(pings[i] - pings[i - 1]).count();
    EXPECT_GT(ms, 60.0) << "ping " << i;
    EXPECT_LT(ms, 160.0) << "ping " << i;
  }

  // A wedged loop: a handler that blocks it for 700 ms (3.5 watchdog half-intervals). No ping
  // may arrive while it blocks; systemd would kill the service after 200 ms.
  std::atomic<long long> block_start{0}, block_end{0};
  auto since = [](Clock::time_point t) { return t.time_since_epoch().count(); };
  boost::asio::post(io_, [&] {
    block_start = since(Clock::now());
    std::this_thread::sleep_for(std::chrono::milliseconds(700));
    block_end = since(Clock::now());
  });
  const auto during = listener_->collect(1.4);
  ASSERT_NE(block_end.load(), 0);
  int inside = 0, after = 0;
  for (const auto& m : during) {
    const auto t = since(m.at);
    // A ping sent just before the block began may be read a moment later: 20 ms of slack.
    if (t > block_start + std::chrono::nanoseconds(std::chrono::milliseconds(20)).count() &&
        t < block_end)
      ++inside;
    if (t >= block_end) ++after;
  }
  EXPECT_EQ(inside, 0) << "WATCHDOG=1 while the loop was blocked";
  EXPECT_GE(after, 4) << "pings resume once the loop runs again (700 ms left of the 1.4 s)";
  EXPECT_NE(log().find("event loop was blocked"), std::string::npos) << log();
}

}  // namespace
}  // namespace gazed::service_test
