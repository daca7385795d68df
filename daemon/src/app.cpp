#include "gazed/daemon/app.hpp"

#include "gazed/config/calibration.hpp"
#include "gazed/config/load.hpp"
#include "gazed/config/reload.hpp"
#include "gazed/daemon/capture_file.hpp"
#include "gazed/daemon/control_json.hpp"
#include "gazed/drivers/capture.hpp"
#include "gazed/serial/serial_line.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <variant>

namespace gazed::daemon {

namespace asio = boost::asio;
using Level = LogEvent::Level;

// --- Helpers ---------------------------------------------------------------------------------

namespace {

// Whole microseconds, the resolution of a capture (gazecap 1 has six fraction digits), so that
// a replay hands the engine the very times the live run did (docs/replay.md "Exactness").
double seconds(serial::Clock::time_point t) {
  return static_cast<double>(
             std::chrono::duration_cast<std::chrono::microseconds>(t.time_since_epoch()).count()) /
         1e6;
}

serial::SerialSettings serial_settings(const config::SerialSettings& s) {
  serial::SerialSettings out;
  out.baud = static_cast<unsigned>(s.baud);
  out.data_bits = s.data_bits;
  out.parity = s.parity == config::Parity::none   ? serial::Parity::none
               : s.parity == config::Parity::even ? serial::Parity::even
                                                  : serial::Parity::odd;
  out.stop_bits = s.stop_bits;
  out.flow_control = s.flow_control == config::FlowControl::none     ? serial::FlowControl::none
                     : s.flow_control == config::FlowControl::rtscts ? serial::FlowControl::rtscts
                                                                     : serial::FlowControl::xonxoff;
  return out;
}

/// Writes every chunk of every line into one gazecap file, and tells the engine when a write
/// to a motor line completed (the loop's latency figure). The file takes whole lines or none
/// (CaptureFile): a full disk pauses the recording, never the loop; said once each way.
class Recorder final : public serial::ChunkRecorder {
 public:
  using Log = std::function<void(Level, const std::string&)>;
  Recorder(CaptureFile* file, std::string path, double start_s,
           std::function<void(std::string_view, double)> on_tx, Log log)
      : file_(file),
        path_(std::move(path)),
        writer_(file ? std::make_unique<drivers::CaptureWriter>(text_) : nullptr),
        on_tx_(std::move(on_tx)),
        log_(std::move(log)),
        start_s_(start_s) {
    if (writer_) {
      const std::vector<drivers::CaptureHeader> header{
          {"tool", "gazed"},
          {"note", "recorded by gazed record.path; t = seconds since gazed opened the capture"},
          {"start_us",
           std::to_string(std::llround(start_s * 1e6))}};  // the engine's clock at t = 0
      writer_->begin(header, start_s);
      put();
    }
  }
  void on_chunk(serial::Clock::time_point t, std::string_view port, serial::Direction dir,
                std::string_view bytes) override {
    const double ts = seconds(t);
    if (dir == serial::Direction::tx) on_tx_(port, ts);
    if (!writer_) return;
    // The line names are the capture's port names (engine::port_name: val, motor, motor.T ...).
    const auto p =
        common::enum_from_name<drivers::CapturePort>(port).value_or(drivers::CapturePort::motor);
    const auto d = dir == serial::Direction::rx ? drivers::CaptureDirection::rx
                                                : drivers::CaptureDirection::tx;
    if (auto err = writer_->record(ts, p, d, bytes); err && !failed_) {
      failed_ = true;
      log_(Level::error, "capture: record refused: " + *err);
    }
    put();
  }
  /// "# event <t> ...": a line opened or lost, a shutdown, a tick (drivers::CaptureEvent;
  /// gazereplay replays them, docs/replay.md). e.t_s: the engine's clock, made capture time here.
  void event(drivers::CaptureEvent e) {
    if (!writer_) return;
    e.t_s = std::max(0.0, e.t_s - start_s_);
    writer_->event(e);
    put();
  }

 private:
  /// Hands what the writer produced to the file; one message when writing stops or resumes,
  /// and a comment in the capture where lines are missing.
  void put() {
    const std::string text = take();
    const CaptureFile::Losses& l = file_->losses();
    const std::string lost =
        std::to_string(l.lines) + " lines (" + std::to_string(l.bytes) + " bytes)";
    std::string note;
    if (l.failing) {
      writer_->comment(lost + " lost so far: record.path could not be written");
      note = take();
    }
    const auto change = file_->put(text, note);
    if (change == CaptureFile::Change::stopped) {
      log_(Level::error, "record.path " + path_ + ": cannot write (" + l.last_error +
                             "): recording paused, stabilization goes on; lost lines are counted "
                             "(status \"record\") and writing resumes when there is room");
    } else if (change == CaptureFile::Change::resumed) {
      log_(Level::info, "record.path " + path_ + ": writing again; " + lost + " lost so far");
    }
  }
  std::string take() {
    std::string text = text_.str();
    text_.str("");
    return text;
  }

  CaptureFile* file_;
  std::string path_;
  std::ostringstream text_;
  std::unique_ptr<drivers::CaptureWriter> writer_;
  std::function<void(std::string_view, double)> on_tx_;
  Log log_;
  double start_s_ = 0;
  bool failed_ = false;
};

/// STATUS= for a phase (docs/daemon.md "Under systemd"): what an operator reads in
/// `systemctl status` and `gazectl status`.
std::string phase_status(Phase p, const char* mode, const std::string& fatal) {
  switch (p) {
    case Phase::starting: return "starting: waiting for VAL samples and the motor controller";
    case Phase::aiming: return "aiming: slewing the cameras onto the target";
    case Phase::stabilizing: return std::string("stabilizing (") + mode + ")";
    case Phase::holding: return "holding: motors stopped until resume";
    case Phase::no_data: return "waiting for VAL: no valid sample, motors stopped";
    case Phase::unreachable:
      return "unreachable: the target cannot be aimed at from here, motors stopped";
    case Phase::motor_fault:
      return "faulted: motor controller fault or line lost, stopping and re-aiming";
    case Phase::stopping: return "stopping: S to the motors";
    case Phase::stopped: return "stopped";
    case Phase::failed: return "failed: " + fatal;
  }
  return "unknown";
}

}  // namespace

EngineSetup engine_setup(const config::Config& config, const kin::HeadGeometry& geometry,
                         std::string& warning) {
  const config::CalibrationLoad cal = config::load_calibration(config.calibration.path);
  if (!cal.ok()) warning = cal.error_message() + " (calibration ignored: offsets 0)";
  EngineSetup setup{config, geometry, cal.offsets_deg, {}};
  setup.save_calibration = [path = config.calibration.path](const std::array<double, 3>& offsets) {
    return config::save_calibration(path, offsets);
  };
  return setup;
}

// --- App -------------------------------------------------------------------------------------

App::App(asio::io_context& io, AppOptions options, LogSink log)
    : io_(io),
      options_(std::move(options)),
      log_(std::move(log)),
      timer_(io),
      watchdog_timer_(io),
      status_timer_(io),
      exit_timer_(io),
      signals_(io, SIGINT, SIGTERM, SIGHUP) {
  start_s_ = now_s();
  options_.config = with_device_overrides(options_, options_.config);
  std::string warning;
  const EngineSetup setup = engine_setup(options_.config, options_.geometry, warning);
  // this->: the parameter `log`, moved from above, hides App::log here.
  if (!warning.empty()) this->log(Level::warn, warning);
  engine_ = std::make_unique<Engine>(setup, start_s_);
}

App::~App() {
  for (auto& l : lines_)
    if (l) l->stop();
}

double App::now_s() const { return seconds(clock_.now()); }

void App::log(Level level, const std::string& message) const {
  if (log_) log_(level, message);
}

std::string App::start() {
  const config::Config& c = options_.config;
  if (c.record.enabled()) {
    capture_file_ = std::make_unique<CaptureFile>();
    if (const std::string err = capture_file_->open(c.record.path); !err.empty()) {
      log(Level::error,
          "record.path " + c.record.path + " cannot be written (" + err + "): recording off");
      capture_file_.reset();
    }
  }
  recorder_ = std::make_shared<Recorder>(
      capture_file_.get(), c.record.path, start_s_,
      [this](std::string_view port, double t) {
        for (Port p = 0; p < lines_.size(); ++p)
          if (lines_[p] && lines_[p]->name() == port) engine_->on_written(p, t);
      },
      [this](Level level, const std::string& message) { log(level, message); });

  // Port 0: VAL; ports 1..n: the motor line(s), named as the engine names them.
  std::vector<std::string> paths{c.val.device};  // with_device_overrides() applied
  if (engine_->motor_ports() == 1) {
    paths.push_back(c.motors.device);
  } else {
    paths.insert(paths.end(), {c.motors.tilt, c.motors.left, c.motors.right});
  }
  for (Port p = 0; p < paths.size(); ++p) {
    serial::SerialLineOptions o;
    o.name = engine_->port_name(p);
    o.path = paths[p];
    const config::SerialSettings& s = p == kValPort
                                          ? static_cast<const config::SerialSettings&>(c.val)
                                          : static_cast<const config::SerialSettings&>(c.motors);
    o.settings = serial_settings(s);
    o.reopen_initial = std::chrono::milliseconds(s.reopen_backoff_ms.min);
    o.reopen_max = std::chrono::milliseconds(s.reopen_backoff_ms.max);
    auto line = std::make_unique<serial::SerialLine>(io_, o, clock_);
    line->set_recorder(recorder_);
    line->set_handlers(serial::StreamHandlers{
        [this, p](serial::Clock::time_point t, std::string_view bytes) {
          if (p == kValPort) {
            engine_->on_val_bytes(seconds(t), bytes);
            // The host's own time: from the read's completion to the commands handed out (a
            // read whose commands wait for the motor window is not counted: motor_wait_us).
            if (write_out() > 0)
              compute_.add(std::chrono::duration<double, std::micro>(clock_.now() - t).count());
          } else {
            engine_->on_motor_bytes(p, seconds(t), bytes);
          }
          flush();
        },
        [this, p](const serial::StreamEvent& e) { on_stream_event(p, e); }});
    lines_.push_back(std::move(line));
  }

  ControlServer::Settings cs;
  cs.path = c.control.socket;
  cs.mode = static_cast<unsigned>(c.control.socket_mode);
  cs.max_line_bytes = static_cast<std::size_t>(c.control.max_line_bytes);
  cs.max_clients = static_cast<std::size_t>(c.control.max_clients);
  cs.max_watch_hz = c.control.max_watch_hz;
  control_ = std::make_unique<ControlServer>(
      io_, cs, [this](const nlohmann::json& req) { return handle_request(req); },
      [this] { return status(); });
  if (control_->start()) return "control.socket " + control_->error();
  if (control_->replaced_stale())
    log(Level::info,
        "control.socket " + c.control.socket + ": replaced a stale socket (nobody listened)");

  for (Port p = 0; p < lines_.size(); ++p)
    if (auto ec = lines_[p]->start())
      log(Level::warn, lines_[p]->name() + " line " + paths[p] + " not open yet (" + ec.message() +
                           "): retrying in the background");
  watch_signals();
  if (auto wd = notifier_.watchdog_interval()) {
    watchdog_timer_.expires_after(*wd / 2);
    kick_watchdog(*wd / 2);
  }
  if (c.log.status_interval_s > 0) {
    struct Ticker {
      App* app;
      std::chrono::nanoseconds period;
      void operator()(const boost::system::error_code& ec) const {
        if (ec || app->finishing_) return;
        app->log_status_line();
        app->status_timer_.expires_at(app->status_timer_.expiry() + period);
        app->status_timer_.async_wait(*this);
      }
    };
    const auto period =
        std::chrono::nanoseconds(static_cast<long long>(c.log.status_interval_s * 1e9));
    status_timer_.expires_after(period);
    status_timer_.async_wait(Ticker{this, period});
  }
  // READY=1 once the loop runs this: the configuration is loaded, the socket listens and the
  // lines are open or being retried (sd_notify(3); the phases that follow go in STATUS=).
  asio::post(io_, [this] {
    if (!finishing_) notify_phase();
  });
  flush();
  return {};
}

void App::notify_phase() {
  const Phase p = engine_->phase();
  const auto mode = engine_->stabilizer().method();
  if (notified_phase_ && *notified_phase_ == p && notified_mode_ == mode)
    return;  // per sample: cheap
  const bool first = !notified_phase_;
  notified_phase_ = p;
  notified_mode_ = mode;
  const std::string text = phase_status(p, control::to_string(mode), engine_->fatal_error());
  if (first)
    notifier_.ready(text);
  else if (p != Phase::stopping && p != Phase::stopped && p != Phase::failed)
    notifier_.status(text);  // stopping and failed are announced with STOPPING=1
}

void App::kick_watchdog(std::chrono::microseconds half) {
  watchdog_timer_.async_wait([this, half](const boost::system::error_code& ec) {
    if (ec || finishing_) return;
    notifier_.watchdog();
    // A wait that ran late means the loop was busy; catching up with a burst of pings would
    // hide that, so the next one is half an interval from now.
    const auto now = asio::steady_timer::clock_type::now();
    if (const auto late = now - watchdog_timer_.expiry(); late > half)
      log(Level::warn,
          "event loop was blocked for " +
              std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(late).count()) +
              " ms (watchdog ping late)");
    const auto next = watchdog_timer_.expiry() + half;
    watchdog_timer_.expires_at(next < now ? now + half : next);
    kick_watchdog(half);
  });
}

void App::watch_signals() {
  signals_.async_wait([this](const boost::system::error_code& ec, int signo) {
    if (ec || finishing_) return;
    if (signo == SIGHUP) {
      reload();
    } else {
      log(Level::info, std::string("signal ") + (signo == SIGTERM ? "SIGTERM" : "SIGINT") +
                           ": stopping the motors");
      shutdown();
    }
    flush();
    watch_signals();
  });
}

void App::shutdown() {
  if (stopping_notified_) return;
  stopping_notified_ = true;
  notifier_.stopping(phase_status(Phase::stopping, "", ""));
  const double t = now_s();
  static_cast<Recorder&>(*recorder_).event({.t_s = t, .kind = drivers::CaptureEventKind::shutdown});
  engine_->request_shutdown(t);
  // Bounded: whatever the motors answer, the process ends within a second.
  exit_timer_.expires_after(std::chrono::seconds(1));
  exit_timer_.async_wait([this](const boost::system::error_code& ec) {
    if (ec || finishing_) return;
    log(Level::warn, "motors did not confirm the stop in time: exiting anyway");
    finish();
  });
  flush();
}

void App::on_stream_event(Port p, const serial::StreamEvent& e) {
  const double t = now_s();
  switch (e.kind) {
    case serial::StreamEvent::Kind::opened:
      log(Level::info, e.message.empty() ? lines_[p]->name() + " line open" : e.message);
      static_cast<Recorder&>(*recorder_)
          .event({.t_s = t,
                  .kind = drivers::CaptureEventKind::up,
                  .port = p,
                  .line = lines_[p]->name()});
      engine_->on_line_up(p, t);
      break;
    case serial::StreamEvent::Kind::closed:
      if (e.reason != serial::CloseReason::stopped) {
        log(Level::error, e.message);
        static_cast<Recorder&>(*recorder_)
            .event({.t_s = t,
                    .kind = drivers::CaptureEventKind::down,
                    .port = p,
                    .line = lines_[p]->name(),
                    .detail = std::string(serial::to_string(e.reason))});
        engine_->on_line_down(p, t, std::string(serial::to_string(e.reason)));
      }
      break;
    case serial::StreamEvent::Kind::open_failed:
      if (e.attempt == 1 || e.attempt % 20 == 0) log(Level::warn, e.message);
      break;
  }
  flush();
}

std::size_t App::write_out() {
  std::size_t motor_writes = 0;
  for (auto& w : engine_->take_writes()) {
    if (w.port >= lines_.size()) continue;
    const auto r = lines_[w.port]->write(w.bytes);
    if (r != serial::WriteResult::queued)
      log(Level::warn, lines_[w.port]->name() + ": write " + std::string(serial::to_string(r)));
    if (w.port != kValPort) ++motor_writes;
  }
  return motor_writes;
}

void App::flush() {
  if (!engine_) return;
  write_out();
  for (auto& e : engine_->take_events()) log(e.level, e.message);
  if (const double t = now_s(); t - summary_s_ >= 0.2) {  // for the screen: 5 Hz is plenty
    summary_s_ = t;
    const auto& c = engine_->commanded_dps();
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "%s (%s), %llu samples, commanded tilt %.3f left %.3f right %.3f °/s",
                  to_string(engine_->phase()), control::to_string(engine_->stabilizer().method()),
                  static_cast<unsigned long long>(engine_->samples()), c[0], c[1], c[2]);
    std::lock_guard lock(summary_mutex_);
    summary_line_ = buf;
  }
  if (notified_phase_) notify_phase();
  if (engine_->finished() && !finishing_) {
    if (engine_->phase() == Phase::failed) {
      log(Level::error, "cannot start: " + engine_->fatal_error());
      exit_code_ = 1;
      if (!stopping_notified_)
        notifier_.stopping(phase_status(Phase::failed, "", engine_->fatal_error()));
      stopping_notified_ = true;
    }
    // Let the last writes (S) reach the device before the lines close.
    exit_timer_.expires_after(std::chrono::milliseconds(50));
    exit_timer_.async_wait([this](const boost::system::error_code&) { finish(); });
    finishing_ = true;
    return;
  }
  schedule();
}

void App::schedule() {
  // The engine's deadline moves with every sample (the VAL watchdog) and every command (its
  // reply timeout), mostly later. Re-arming the timer each time costs a cancelled wait (one more
  // handler through the loop) and a timerfd update per sample, so the timer is only moved
  // earlier: a wait that fires before the deadline ticks the engine early, which is harmless
  // (on_tick acts on what is due at that moment), and arms it again (docs/performance.md).
  const double deadline = engine_->next_deadline_s();
  if (!std::isfinite(deadline)) {
    if (std::isfinite(armed_s_)) timer_.cancel();
    armed_s_ = kNotArmed;
    return;
  }
  if (armed_s_ <= deadline) return;
  armed_s_ = deadline;
  const double wait = std::max(0.0, deadline - now_s());
  timer_.expires_after(std::chrono::nanoseconds(static_cast<long long>(wait * 1e9) + 1000));
  timer_.async_wait([this](const boost::system::error_code& ec) { on_timer(ec); });
}

void App::on_timer(const boost::system::error_code& ec) {
  if (ec || finishing_) return;  // cancelled: a newer wait is pending, or none is needed
  armed_s_ = kNotArmed;
  const double t = now_s();
  static_cast<Recorder&>(*recorder_).event({.t_s = t, .kind = drivers::CaptureEventKind::tick});
  engine_->on_tick(t);
  flush();
}

void App::finish() {
  finishing_ = true;
  timer_.cancel();
  watchdog_timer_.cancel();
  status_timer_.cancel();
  exit_timer_.cancel();
  boost::system::error_code ignored;
  signals_.cancel(ignored);
  if (control_) control_->stop();
  for (auto& l : lines_) l->stop();
}

nlohmann::json App::reload() {
  notifier_.reloading();
  const double t = now_s();
  nlohmann::json reply;
  config::LoadResult loaded =
      load_for_instance(options_.config_path, options_.instance ? &*options_.instance : nullptr);
  if (loaded.ok()) loaded.config = with_device_overrides(options_, *loaded.config);
  if (!loaded.ok()) {
    std::string all;
    for (const auto& m : loaded.messages()) {
      log(Level::error, "reload refused: " + m);
      all += (all.empty() ? "" : "; ") + m;
    }
    last_reload_ = "refused: " + all;
    reply = {{"ok", false}, {"error", "reload refused, old configuration kept: " + all}};
  } else {
    const config::ReloadDecision d = config::check_reload(engine_->config(), *loaded.config);
    if (!d.accepted) {
      std::string all;
      for (const auto& r : d.refusals) {
        log(Level::error, "reload refused: " + r);
        all += (all.empty() ? "" : "; ") + r;
      }
      last_reload_ = "refused: " + all;
      reply = {{"ok", false}, {"error", "reload refused, old configuration kept: " + all}};
    } else {
      const auto applied = engine_->reload(*loaded.config, t);
      options_.config = *loaded.config;
      ++generation_;
      last_reload_ = "ok (" + std::to_string(d.changes.size()) + " changes)";
      log(Level::info, "reload: generation " + std::to_string(generation_) + ", " +
                           std::to_string(d.changes.size()) + " field(s) changed");
      for (const auto& ch : d.changes)
        log(Level::info, "  " + ch.path + ": " + ch.old_value + " -> " + ch.new_value);
      reply = {{"ok", true},
               {"message", last_reload_},
               {"generation", generation_},
               {"applied", applied}};
    }
  }
  // RELOADING=1 is always ended by READY=1, the new file taken or refused (systemd.service(5)).
  const Phase p = engine_->phase();
  notifier_.ready(
      phase_status(p, control::to_string(engine_->stabilizer().method()), engine_->fatal_error()) +
      (reply.value("ok", false) ? " (reloaded)" : " (reload refused, old configuration kept)"));
  notified_phase_ = p;
  notified_mode_ = engine_->stabilizer().method();
  flush();
  return reply;
}

std::string App::summary_line() const {
  std::lock_guard lock(summary_mutex_);
  return summary_line_;
}

nlohmann::json App::handle_request(const nlohmann::json& req) {
  const nlohmann::json reply = answer_request(
      req, *engine_, now_s(), {[this] { return reload(); }, [this] { return status(); }});
  flush();
  return reply;
}

void App::log_status_line() {
  const engine::Status s = engine_->status(now_s());
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "status: %s (%s), samples %llu, compute p99 %.1f us, motor wait p99 %.1f us, "
                "sample to written p99 %.1f us",
                to_string(s.phase), control::to_string(s.mode),
                static_cast<unsigned long long>(engine_->samples()), compute_.quantile(0.99),
                s.motor_wait.quantile(0.99), s.latency.quantile(0.99));
  log(Level::info, buf);
}

nlohmann::json App::status() const {
  const double t = now_s();
  nlohmann::json s = to_json(engine_->status(t));
  s["compute_us"] = to_json(compute_, false);
  s["config"] = {
      {"generation", generation_}, {"path", options_.config_path}, {"last_reload", last_reload_}};
  s["uptime_s"] = t - start_s_;
  // What the service manager was told (STATUS=), and whether one listens.
  s["service"] = {{"status", notifier_.last_status()},
                  {"ready", notifier_.is_ready()},
                  {"notify", notifier_.active()},
                  {"instance", options_.instance ? options_.instance->name : std::string()}};
  nlohmann::json lines;
  for (const auto& l : lines_) {
    const auto c = l->counters();
    lines[l->name()] = {{"open", l->is_open()},
                        {"bytes_read", c.bytes_read},
                        {"bytes_written", c.bytes_written},
                        {"device_losses", c.device_losses},
                        {"opens", c.opens},
                        {"writes_refused", c.writes_refused_closed + c.writes_refused_full}};
  }
  s["lines"] = lines;
  if (capture_file_) {
    const CaptureFile::Losses& l = capture_file_->losses();
    s["record"] = {{"path", options_.config.record.path},
                   {"writing", !l.failing},
                   {"lost_lines", l.lines},
                   {"lost_bytes", l.bytes},
                   {"episodes", l.episodes}};
  }
  return s;
}

}  // namespace gazed::daemon
