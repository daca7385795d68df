// The Engine orchestrates its parts (docs/architecture.md): bytes in through VAL ingest, the
// sample gate, the supervisor and the stabilizer, commands out through the motor links. The
// operator's commands are in commands.cpp, the status in status.cpp.

#include "gazed/engine/engine.hpp"

#include "gazed/engine/config_binding.hpp"
#include "gazed/engine/motor_timing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gazed::engine {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

Engine::Engine(const EngineSetup& setup, double t_s)
    : config_(setup.config),
      head_(setup.geometry, setup.config.head.tool()),
      stabilizer_(head_, stabilizer_config(setup.config)),
      links_(setup.config.motors.per_axis() ? drivers::MotorTopology::line_per_axis
                                            : drivers::MotorTopology::shared_line,
             motor_link_config(setup.config)),
      ingest_(setup.config),
      supervisor_(Supervisor::Parts{config_, head_, gate_, stabilizer_, links_, log_},
                  setup.calibration_offsets_deg),
      save_calibration_(setup.save_calibration),
      tracker_(tracker_config(setup.config)) {
  stabilizer_.set_target(target_lab_mm(config_.stabilization),
                         target_velocity_lab_mm_s(config_.stabilization), t_s);
  if (const auto& e = stabilizer_.config_error(); !e.ok())
    supervisor_.fail_at_start(std::string("stabilizer configuration: ") + e.field + ": " +
                              e.problem);
  else if (!tracker_.config().valid())
    supervisor_.fail_at_start(
        "tracker configuration: tracker.filter_theta gives an unstable filter");
}

// --- Inputs ----------------------------------------------------------------------------------

void Engine::on_val_bytes(double t_s, std::string_view bytes) {
  if (finished()) return;
  const double not_before_s = gate_.last() ? gate_.last()->t_s : -kInf;
  for (const ValFrame& frame : ingest_.on_bytes(t_s, bytes, not_before_s)) handle_frame(frame, t_s);
  pump(t_s);
}

void Engine::handle_frame(const ValFrame& frame, double t_now_s) {
  using Fate = FrameObservation::Fate;
  using Verdict = control::SampleGate::Verdict;
  if (!frame.loc) {
    ++samples_ignored_;
    log_.warn("VAL sample gives a non-finite location: ignored");
    if (observer_) observe(frame, t_now_s, Fate::non_finite, Verdict::accepted, nullptr);
    return;
  }
  // The plausibility gates (docs/daemon.md "Line noise"): speed, acceleration, and the residual
  // against the filter's prediction, judged with the target's distance as the lever.
  track_target(t_now_s);  // a streamed target (observations.cpp): moved to now
  const config::StabilizationConfig& st = config_.stabilization;
  const control::GatedSample candidate{frame.t_s, frame.age_s, *frame.loc};
  // Not on a polled (probocom) line: at its 15 Hz a held sample costs more than the lies it
  // catches (docs/daemon.md "Residual gate").
  control::ResidualCheck check{&stabilizer_.filter(), 0.0,
                               ingest_.polled() ? 0.0 : st.residual_gate_deg};
  if (gate_.last())
    check.lever_mm =
        (stabilizer_.target_at(frame.t_s) - kin::lab_position(gate_.last()->loc)).norm();
  // A precision point's joints are rounded (issue 13): a residual within what that rounding
  // can do is no lie.
  if (check.floor_deg > 0)
    check.floor_deg =
        std::max(check.floor_deg, ingest_.rounding_gaze_deg(frame.raw, check.lever_mm));
  const control::SampleGate::Admission admitted =
      gate_.admit(candidate, st.restart_gap_ms / 1000.0, check);
  if (admitted.count == 0 && observer_)
    observe(frame, t_now_s, Fate::refused, admitted.verdict, nullptr);  // refused or held
  // The samples to step: this one, or a held one the next confirmed and this one.
  for (std::uint8_t i = 0; i < admitted.count; ++i) {
    const control::GatedSample& g = admitted.release[i];
    const ValFrame released{frame.raw, g.loc, g.t_s, g.age_s};
    last_kind_ = frame.raw.kind;
    if (!supervisor_.on_sample(t_now_s)) {
      if (observer_) observe(released, t_now_s, Fate::taken, Verdict::accepted, nullptr);
      continue;
    }
    const control::PoseSample sample{g.t_s, g.age_s, g.loc};
    const control::StepResult& r = stabilizer_.step(
        sample, t_now_s, motor_line_timing(links_, t_now_s, supervisor_.commanded_dps()));
    supervisor_.after_step(r, t_now_s);
    apply(r, sample.t_s);
    if (observer_) observe(released, t_now_s, Fate::stepped, Verdict::accepted, &r);
  }
}

void Engine::observe(const ValFrame& frame, double t_now_s, FrameObservation::Fate fate,
                     control::SampleGate::Verdict verdict, const control::StepResult* step) {
  observer_->on_frame(FrameObservation{t_now_s, frame.t_s, frame.age_s, frame.loc, fate, verdict,
                                       supervisor_.phase(), step});
}

void Engine::apply(const control::StepResult& r, double t_sample_s) {
  bool sent = false;
  for (kin::Axis a : kin::kAxes) {
    const control::AxisCommand& c = r.axes[kin::axis_index(a)];
    if (!c.send) continue;
    // The stabilizer never gives a non-finite velocity; the link refuses one too.
    if (!std::isfinite(c.velocity_dps)) continue;
    if (links_.set_velocity(a, c.velocity_dps) == drivers::MotorRequest::queued)
      queued_sample_s_[kin::axis_index(a)] = t_sample_s;  // a newer one replaces an unsent one
    supervisor_.commanded(a, c.velocity_dps);
    sent = true;
  }
  if (!sent) return;
  for (Port port = 1; port <= links_.line_count(); ++port)
    if (!latency_pending_s_[port]) latency_pending_s_[port] = t_sample_s;
}

void Engine::on_motor_bytes(Port port, double t_s, std::string_view bytes) {
  if (port < 1 || port > links_.line_count()) return;
  // A read that returns more than one reply (the loop was late) stamps each by the bytes
  // behind its LF at the line's rate, as VAL's frames are: the link dates executions by them.
  const double byte_s = static_cast<double>(config_.motors.bits_per_byte()) / config_.motors.baud;
  auto report = [&](const drivers::MotorLinkReport& r) { supervisor_.on_motor_report(r); };
  while (!bytes.empty()) {
    const std::size_t lf = bytes.find('\n');
    const std::size_t n = lf == std::string_view::npos ? bytes.size() : lf + 1;
    const double behind = static_cast<double>(bytes.size() - n) * byte_s;
    links_.line(port - 1).on_bytes(bytes.substr(0, n), t_s - behind, report);
    bytes.remove_prefix(n);
  }
  supervisor_.after_motor_bytes(t_s);
  pump(t_s);
}

void Engine::on_line_up(Port port, double t_s) {
  if (port >= kMaxPorts) return;
  if (port == kValPort) ingest_.on_line_up();
  supervisor_.on_line_up(port, t_s);
  pump(t_s);
}

void Engine::on_line_down(Port port, double t_s, const std::string& why) {
  if (port >= kMaxPorts) return;
  latency_pending_s_[port].reset();
  for (kin::Axis a : kin::kAxes)
    if (port != kValPort && links_.line_of(a) == port - 1)
      queued_sample_s_[kin::axis_index(a)].reset();
  const bool stopping = phase() == Phase::stopping;
  supervisor_.on_line_down(port, t_s, why);
  if (!stopping) pump(t_s);
}

void Engine::on_written(Port port, double t_s) {
  if (port >= kMaxPorts || !latency_pending_s_[port]) return;
  latency_.add((t_s - *latency_pending_s_[port]) * 1e6);
  latency_pending_s_[port].reset();
}

void Engine::on_tick(double t_s) {
  if (finished()) return;
  if (supervisor_.on_tick(t_s)) pump(t_s);
}

void Engine::request_shutdown(double t_s) {
  if (supervisor_.request_shutdown(t_s)) pump(t_s);
}

std::vector<std::string> Engine::reload(const config::Config& next, double t_s) {
  // Every reloadable field is applied here, at this sample boundary, or none is (docs/daemon.md
  // "Reload"), part by part as each field declares (the config binding's plan).
  const ReloadPlan plan = plan_reload(config_, next);
  if (plan.changed.empty()) return {};
  if (plan.not_reloadable) {
    log_.error("reload: " + *plan.not_reloadable + " is not reloadable: nothing applied");
    return {};
  }
  // Checked before anything changes.
  if (const auto bad = check_retune(plan, next, ingest_.polled())) {
    log_.error("reload: " + *bad + ": nothing applied");
    return {};
  }
  const control::Method method_before = stabilizer_.method();
  const control::StabilizerConfig stabilizer_next = stabilizer_config(next);
  if (const control::ConfigError e =
          plan.stabilizer ? stabilizer_.reconfigure(stabilizer_next) : control::ConfigError{};
      !e.ok()) {
    log_.error(std::string("reload: stabilizer configuration: ") + e.field + ": " + e.problem +
               ": nothing applied");
    return {};
  }
  if (plan.motor_links) {
    const drivers::MotorLinkConfig links_next = motor_link_config(next);
    links_.retune(links_next.position_period_s, links_next.limits);
  }
  if (plan.poller) ingest_.set_poll_rate_hz(next.val.poll_hz);
  config_ = next;
  tracker_.set_config(tracker_config(next));
  if (stabilizer_next.method != method_before)
    log_.info(std::string("mode switching to ") + control::to_string(stabilizer_next.method) +
              " (bumpless)");
  if (plan.target) {
    tracker_.reset();  // the operator's target ends a streamed one
    stabilizer_.set_target(target_lab_mm(next.stabilization),
                           target_velocity_lab_mm_s(next.stabilization), t_s);
    supervisor_.retarget(t_s, false);
  }
  pump(t_s);
  return plan.changed;
}

// --- Outputs ---------------------------------------------------------------------------------

void Engine::pump(double t_s) {
  for (std::size_t i = 0; i < links_.line_count(); ++i) {
    const Port port = i + 1;
    if (!supervisor_.line_up(port)) continue;
    drivers::MotorLink& link = links_.line(i);
    std::string out;
    while (auto line = link.poll(t_s)) out.append(line->view());
    note_released(i, t_s);
    if (!out.empty()) writes_.push_back(Write{port, std::move(out)});
  }
  if (ingest_.polled() && supervisor_.line_up(kValPort) && !finished()) {
    std::string out;
    ingest_.poll(t_s, out);
    if (!out.empty()) writes_.push_back(Write{kValPort, std::move(out)});
  }
}

void Engine::note_released(std::size_t line, double t_s) {
  const drivers::MotorLink& link = links_.line(line);
  // A stop drops what is queued, and a slew (aiming) replaces it: not released, not counted.
  const std::uint64_t discards = link.events()[drivers::MotorLinkEvent::discarded_by_stop];
  const bool dropped = std::exchange(discards_seen_[line], discards) != discards;
  const Phase p = phase();
  const bool commanding = p == Phase::stabilizing || p == Phase::unreachable ||
                          p == Phase::holding || p == Phase::no_data;
  for (kin::Axis a : kin::kAxes) {
    std::optional<double>& queued = queued_sample_s_[kin::axis_index(a)];
    if (!queued || links_.line_of(a) != line) continue;
    if (dropped || !commanding) {
      queued.reset();
    } else if (!link.motion_queued(a)) {
      motor_wait_.add((t_s - *queued) * 1e6);
      queued.reset();
    }
  }
}

std::vector<Write> Engine::take_writes() { return std::exchange(writes_, {}); }

double Engine::next_deadline_s() const {
  if (finished()) return kInf;
  double d = kInf;
  for (std::size_t i = 0; i < links_.line_count(); ++i)
    if (supervisor_.line_up(i + 1)) d = std::min(d, links_.line(i).next_deadline_s());
  if (supervisor_.line_up(kValPort)) d = std::min(d, ingest_.next_deadline_s());
  return std::min(d, supervisor_.next_deadline_s());
}

}  // namespace gazed::engine
