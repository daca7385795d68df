// The Engine on a virtual clock (docs/replay.md "Virtual clock"): the same calls the Asio shell
// (daemon/src/app.cpp) makes, at the capture's times instead of the clock's.

#include "gazed/config/head_file.hpp"
#include "gazed/engine/engine.hpp"
#include "gazed/replay/replay.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <stdexcept>

namespace gazed::replay {

namespace {
// App::schedule() sets its timer 1 µs past the deadline; the replay ticks there too.
constexpr double kTimerSlackS = 1e-6;
// A deadline that does not move after a tick is not ticked again at the same time.
constexpr int kMaxTicksPerInstant = 64;
// The most a live tick is taken to have been late (beyond it the deadline is ticked on time).
constexpr double kMaxTickLatencyS = 0.050;
}  // namespace

std::vector<TimedChunk> replay_virtual(const Input& input, const config::Config& config,
                                       const std::array<double, 3>& calibration_offsets_deg,
                                       const Progress& progress, bool align_ticks,
                                       const sim::RecordSink& record) {
  engine::EngineSetup setup{config, {}, calibration_offsets_deg};
  {
    const auto g = config::resolve_head_profile(config.head.profile);
    if (!g.ok()) throw std::runtime_error("head.profile: " + g.error_message());
    setup.geometry = *g.geometry;
  }
  // The live engine's clock: whole microseconds from start_us (the header gazed writes; 0 for
  // other inputs), so every time below is the very double the live engine was given.
  std::int64_t start_us = 0;
  if (const std::string h = input.header_value("start_us"); !h.empty()) {
    const auto us = start_us_of(h);
    if (!us)
      throw std::runtime_error("header start_us: \"" + h +
                               "\" is not whole microseconds (0 .. 10^15)");
    start_us = *us;
  }
  const auto abs_of = [&](double t_rel) {
    return static_cast<double>(start_us + std::llround(t_rel * 1e6)) / 1e6;
  };
  const auto rel_of = [&](double t_abs) {
    return static_cast<double>(std::llround(t_abs * 1e6) - start_us) / 1e6;
  };
  engine::Engine engine(setup, abs_of(0.0));
  // The capture's motor lines must be the configuration's: `motor` for a shared line,
  // motor.T/L/R for a line per axis (docs/replay.md "Captures").
  const bool per_axis = engine.motor_ports() == 3;
  for (const auto& r : input.capture.records)
    if (drivers::is_motor_port(r.port) && (r.port == drivers::CapturePort::motor) == per_axis)
      throw std::runtime_error(std::string("the capture has a record of line ") +
                               std::string(drivers::name(r.port)) + " but the configuration has " +
                               (per_axis ? "one motor line per axis (motor.T, motor.L, motor.R)"
                                         : "one shared motor line (motor)"));

  std::unique_ptr<sim::RunRecorder> recorder;
  if (record) {
    recorder = std::make_unique<sim::RunRecorder>(engine, record, abs_of(0.0));
    engine.set_observer(recorder.get());
  }
  std::vector<TimedChunk> out;
  const auto flush = [&](double t) {
    for (auto& w : engine.take_writes()) {
      if (w.bytes.empty()) continue;
      out.push_back(
          TimedChunk{rel_of(t), drivers::capture_port_of(w.port, per_axis), std::move(w.bytes)});
      engine.on_written(w.port, t);
    }
    const std::vector<engine::LogEvent> events = engine.take_events();
    if (recorder) recorder->after(t, events);
  };
  // The live shell ticked when its timer fired: at the deadline plus its latency, which on a
  // loaded machine reaches 10 ms and more (docs/replay.md "Replaying"). A tick that wrote
  // something left a tx record; so a deadline is ticked at the first tx record of the capture
  // at or after it, if that comes before the next rx record or event (any later and the live
  // engine handled the deadline with that input: the replay ticks just before it), else 1 µs
  // after the deadline as App::schedule() asks. Only the capture decides: still deterministic.
  std::vector<double> tx_times;
  for (const auto& r : input.capture.records)
    if (r.dir == drivers::CaptureDirection::tx) tx_times.push_back(abs_of(r.t_s));
  double now = abs_of(0.0);
  const auto tick_until = [&](double t_next) {
    int same = 0;
    double last = -1;
    while (!engine.finished() && !input.has_ticks) {
      const double d = engine.next_deadline_s();
      if (!std::isfinite(d)) break;
      double at = std::max(now, d + kTimerSlackS);
      if (at > t_next) break;
      if (align_ticks) {
        const auto tx = std::lower_bound(tx_times.begin(), tx_times.end(), d);
        const double live = tx != tx_times.end() ? *tx : t_next;
        at = std::max(at, std::min({live, t_next, d + kMaxTickLatencyS}));
      }
      at = static_cast<double>(std::llround(at * 1e6)) / 1e6;  // the shell's microseconds
      if (at > t_next) break;
      if (at == last && ++same > kMaxTicksPerInstant) break;
      last = at;
      now = at;
      engine.on_tick(now);
      flush(now);
    }
  };

  flush(now);
  const std::vector<Step> steps = input.steps();
  double next_report = 0;
  for (const Step& s : steps) {
    tick_until(abs_of(s.t_s));
    if (engine.finished()) break;
    now = std::max(now, abs_of(s.t_s));
    if (s.record) {
      if (s.record->port == drivers::CapturePort::val)
        engine.on_val_bytes(now, s.record->bytes);
      else
        engine.on_motor_bytes(drivers::capture_port_number(s.record->port), now, s.record->bytes);
    } else {
      const drivers::CaptureEvent& e = *s.event;
      switch (e.kind) {
        case drivers::CaptureEventKind::up: engine.on_line_up(e.port, now); break;
        case drivers::CaptureEventKind::down: engine.on_line_down(e.port, now, e.detail); break;
        case drivers::CaptureEventKind::shutdown: engine.request_shutdown(now); break;
        case drivers::CaptureEventKind::tick: engine.on_tick(now); break;
      }
    }
    flush(now);
    if (progress.report && s.t_s >= next_report) {
      progress.report(s.t_s, input.end_s);
      next_report = s.t_s + input.end_s / 100.0;
    }
  }
  tick_until(abs_of(input.end_s));
  if (progress.report) progress.report(input.end_s, input.end_s);
  if (recorder) recorder->finish();
  engine.set_observer(nullptr);
  return out;
}

}  // namespace gazed::replay
