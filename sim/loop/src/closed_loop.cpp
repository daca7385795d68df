#include "gazed/sim/closed_loop.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gazed::sim {

namespace {

/// A stream of the world's seed of its own (the world's use 0..0x6661756c74).
constexpr std::uint64_t kReadJitterStream = 0x6a6974746572ULL;
/// The scenario's target events are listed up to a week (gazesim's longest run).
constexpr double kLongestRunS = 7 * 24 * 3600.0;

/// What the operator gives gazed for a target (what `gazectl target` or a reload sets).
void set_target(config::StabilizationConfig& st, const TargetState& target) {
  for (std::size_t i = 0; i < 3; ++i) {
    st.target_lab_mm[i] = target.position_lab[static_cast<Eigen::Index>(i)];
    st.target_velocity_lab_mm_s[i] = target.velocity_lab[static_cast<Eigen::Index>(i)];
  }
}

bool steps_stabilizer(engine::Phase p) {
  return p == engine::Phase::stabilizing || p == engine::Phase::unreachable ||
         p == engine::Phase::holding;
}

}  // namespace

std::string check(const LoopOptions& o) {
  const DeviceWorldConfig& w = o.world;
  if (!make_scenario(w.scenario, w.seed)) {
    std::string known;
    for (const std::string& n : scenario_names()) known += (known.empty() ? "" : ", ") + n;
    return "unknown scenario '" + w.scenario + "' (" + known + ")";
  }
  if (w.val_playback && w.val_playback->poses.empty())
    return "a VAL playback needs at least one pose";
  if (!(w.val.baud > 0 && w.motor_baud > 0 && w.val.bits_per_byte > 0 && w.motor_bits_per_byte > 0))
    return "the lines' baud rates and bits per byte must be positive";
  if (!(w.val.noise_mm >= 0 && w.val.noise_deg >= 0 && w.val.frame_gap_s >= 0 &&
        w.val.probocom_cycle_s >= 0))
    return "VAL's noise, frame gap and probocom cycle must be >= 0";
  // "C" + 6 x (" " + 14 columns) is 91 bytes; 15 columns would pass PROTOCOLS.md's 96.
  if (w.val.field_width < 0 || w.val.field_width > 14)
    return "val field width must be 0 .. 14 (wider lines exceed PROTOCOLS.md's 96 bytes), got " +
           std::to_string(w.val.field_width);
  if (!(w.motor.lag_s >= 0 && w.motor.period_s > 0 && w.motor.buffer_size > 0))
    return "the motors' lag must be >= 0, their period and buffer positive";
  if (w.motor_per_axis != o.config.motors.per_axis())
    return "world.motor_per_axis must match the configuration's motor lines (motors.tilt/left/"
           "right for one controller per axis)";
  if (!(w.truth_period_s > 0)) return "truth_period_s must be positive";
  if (!(o.read_jitter_s >= 0)) return "read_jitter_s must be >= 0";
  for (const ModeSwitch& s : o.switches)
    if (!(s.t_s >= 0)) return "a method switch's time must be >= 0";
  return {};
}

namespace {
const LoopOptions& checked(const LoopOptions& o) {
  if (const std::string problem = check(o); !problem.empty()) throw std::invalid_argument(problem);
  return o;
}
}  // namespace

ClosedLoop::ClosedLoop(const LoopOptions& o)
    : options_(checked(o)),
      truth_head_(o.world.geometry),
      truth_eval_(truth_head_),
      jitter_rng_(Rng::derived(o.world.seed, kReadJitterStream)) {
  world_ = std::make_unique<DeviceWorld>(options_.world, 0.0);
  config::Config config = options_.config;
  if (options_.scenario_targets) {
    extend_targets();
    if (!targets_.empty()) {
      set_target(config.stabilization, targets_.front().target);
      next_target_ = 1;
    }
  }
  for (std::size_t i = 0; i < options_.switches.size(); ++i)
    actions_.push_back({options_.switches[i].t_s, i});
  std::stable_sort(actions_.begin(), actions_.end(),
                   [](const Action& a, const Action& b) { return a.t_s < b.t_s; });
  engine_ = std::make_unique<engine::Engine>(
      engine::EngineSetup{config, options_.world.geometry, options_.calibration_offsets_deg,
                          options_.save_calibration},
      0.0);
  world_->set_truth_observer([this](const TruthSample& s) { on_truth(s); });
  for (engine::Port p = 0; p <= engine_->motor_ports(); ++p) engine_->on_line_up(p, 0.0);
  flush(0.0);
}

void ClosedLoop::set_truth_sink(TruthSink sink, bool with_aim) {
  truth_sink_ = std::move(sink);
  truth_with_aim_ = with_aim;
}

std::array<double, 3> ClosedLoop::true_aim_deg(double t_s) const {
  const kin::AimResult a = truth_head_.aim(world_->true_loc(t_s), world_->target(t_s));
  return {kin::rad_to_deg(a.angles.tilt), kin::rad_to_deg(a.angles.pan_left),
          kin::rad_to_deg(a.angles.pan_right)};
}

void ClosedLoop::set_record_sink(RecordSink sink) {
  // The truth of a row: the true pose when VAL took it (its velocity by a central difference
  // of the scenario's pose over 1 ms); the controller's angles and the gaze error they give
  // (sim/truth.hpp) at the row's time, the world's present (it has advanced to it).
  TruthProvider truth = [this](double t_s, double t_pose_s) {
    TruthAt t;
    t.loc = world_->true_loc(t_pose_s);
    constexpr double h = 0.0005;
    const Scenario& sc = world_->scenario();
    const kin::Vec3 v =
        (sc.arm(t_pose_s + h).position_lab - sc.arm(t_pose_s - h).position_lab) / (2 * h);
    kin::HeadAngles motors;
    double* angle[3] = {&motors.tilt, &motors.pan_left, &motors.pan_right};
    for (std::size_t i = 0; i < 3; ++i) {
      t.velocity_mm_s[i] = v[static_cast<Eigen::Index>(i)];
      t.motor_deg[i] = world_->motor_angle_deg(drivers::kAxes[i]);
      *angle[i] = kin::deg_to_rad(t.motor_deg[i]);
    }
    const GazeErrors g = truth_eval_.evaluate(sc.arm(t_s), motors, world_->target(t_s));
    for (std::size_t side = 0; side < 2; ++side)
      t.gaze_deg[side] = kin::rad_to_deg(g.angle_rad[side]);
    return t;
  };
  recorder_ = std::make_unique<RunRecorder>(*engine_, std::move(sink), 0.0, std::move(truth));
  engine_->set_observer(recorder_.get());
}

void ClosedLoop::finish_record() {
  if (recorder_) recorder_->finish();
}

void ClosedLoop::on_truth(const TruthSample& s) {
  if (!truth_sink_) return;
  TruthRecord r;
  r.t_s = s.t_s;
  r.error_deg = s.error_deg;
  r.error_mm = s.error_mm;
  r.motor_deg = s.motor_deg;
  r.counted = s.counted;
  if (truth_with_aim_) r.aim_deg = true_aim_deg(s.t_s);
  r.command_dps = engine_->commanded_dps();
  r.status = engine_->stabilizer().last().status;
  truth_sink_(r);
}

void ClosedLoop::extend_targets() {
  // The scenario lists its target events up to a horizon; it is doubled as the run goes on.
  targets_horizon_s_ = targets_horizon_s_ > 0 ? 2 * targets_horizon_s_ : 600.0;
  const double done_s = next_target_ > 0 ? targets_[next_target_ - 1].t_s : -1.0;
  std::vector<TargetEvent> all = world_->scenario().target_events(targets_horizon_s_);
  std::erase_if(all, [&](const TargetEvent& e) { return e.t_s <= done_s; });
  targets_.erase(targets_.begin() + static_cast<std::ptrdiff_t>(next_target_), targets_.end());
  targets_.insert(targets_.end(), all.begin(), all.end());
}

double ClosedLoop::next_action_s() const {
  double t = kNeverS;
  if (next_action_ < actions_.size()) t = actions_[next_action_].t_s;
  if (next_target_ < targets_.size()) t = std::min(t, targets_[next_target_].t_s);
  if (!val_pending_.empty()) t = std::min(t, val_pending_.front().t_s);
  return t;
}

void ClosedLoop::apply_actions(double t_s) {
  while (next_action_ < actions_.size() && actions_[next_action_].t_s <= t_s) {
    config::Config next = engine_->config();
    next.stabilization.mode = options_.switches[actions_[next_action_].index].mode;
    engine_->reload(next, t_s);
    ++next_action_;
  }
  while (next_target_ < targets_.size() && targets_[next_target_].t_s <= t_s) {
    config::Config next = engine_->config();
    set_target(next.stabilization, targets_[next_target_].target);
    engine_->reload(next, t_s);
    if (++next_target_ == targets_.size() && targets_horizon_s_ < kLongestRunS) extend_targets();
  }
}

void ClosedLoop::deliver_val(double t_s) {
  for (Delivery& d : world_->take_val()) {
    if (val_closed_) continue;
    if (options_.read_jitter_s > 0) {
      d.t_s = std::max(last_val_read_s_, d.t_s + jitter_rng_.uniform(0.0, options_.read_jitter_s));
      last_val_read_s_ = d.t_s;
      val_pending_.push_back(std::move(d));
    } else {
      engine_->on_val_bytes(d.t_s, d.bytes);
    }
  }
  while (!val_pending_.empty() && val_pending_.front().t_s <= t_s) {
    if (!val_closed_) engine_->on_val_bytes(val_pending_.front().t_s, val_pending_.front().bytes);
    val_pending_.pop_front();
  }
}

void ClosedLoop::run_until(double t_end_s, const std::function<void(double)>& each) {
  while (t_ < t_end_s) {
    const double t =
        std::min({world_->next_output_s(), engine_->next_deadline_s(), next_action_s(), t_end_s});
    t_ = std::max(t_, t);
    world_->advance(t_);
    if (world_->val_closed() != val_closed_) {
      val_closed_ = world_->val_closed();
      if (val_closed_) {
        engine_->on_line_down(engine::kValPort, t_, "end_of_file");
        val_pending_.clear();
      } else {
        engine_->on_line_up(engine::kValPort, t_);
      }
    }
    deliver_val(t_);
    for (std::size_t line = 0; line < world_->motor_lines(); ++line)
      for (const Delivery& d : world_->take_motor(line)) {
        host_.reply_lines +=
            static_cast<std::uint64_t>(std::count(d.bytes.begin(), d.bytes.end(), '\n'));
        engine_->on_motor_bytes(static_cast<engine::Port>(line + 1), d.t_s, d.bytes);
      }
    apply_actions(t_);
    engine_->on_tick(t_);
    flush(t_);
    if (each) each(t_);
    if (engine_->finished() && t_ >= t_end_s) break;
  }
}

void ClosedLoop::note_engine(double t_s) {
  const std::uint64_t n = engine_->samples();
  host_.samples = n;
  if (n != samples_seen_) {
    if (host_.first_sample_s < 0) host_.first_sample_s = t_s;
    host_.last_sample_s = t_s;
    if (steps_stabilizer(engine_->phase())) {
      // Each new sample ran a step; the stabilizer keeps the last one's result.
      const control::StepResult& r = engine_->stabilizer().last();
      host_.steps += n - samples_seen_;
      host_.status_counts[static_cast<std::size_t>(r.status)] += n - samples_seen_;
      for (const control::AxisCommand& a : r.axes) host_.velocities_decided += a.send ? 1 : 0;
    }
    samples_seen_ = n;
  }
  if (host_.ready_s < 0 && engine_->ready()) {
    host_.ready_s = t_s;
    if (options_.truth_from_ready)
      world_->count_truth_from(std::max(t_s, options_.world.truth_from_s));
  }
}

void ClosedLoop::flush(double t_s) {
  for (engine::Write& w : engine_->take_writes()) {
    if (w.port == engine::kValPort) {
      world_->host_to_val(t_s, w.bytes);
    } else {
      world_->host_to_motor(w.port - 1, t_s, w.bytes);  // the engine's line is the world's
      if (options_.keep_motor_tx) motor_tx_ += w.bytes;
      for (char c : w.bytes) {
        motor_line_ += c;
        if (c != '\r') continue;
        ++host_.command_lines;
        host_.velocity_lines += motor_line_[0] == 'V';
        host_.position_lines += motor_line_[0] == 'P';
        if (command_sink_) command_sink_(t_s, motor_line_);
        motor_line_.clear();
      }
      host_.max_unanswered =
          std::max(host_.max_unanswered,
                   host_.command_lines - std::min(host_.command_lines, host_.reply_lines));
    }
    engine_->on_written(w.port, t_s);
  }
  std::vector<engine::LogEvent> events = engine_->take_events();
  if (recorder_) recorder_->after(t_s, events);
  for (engine::LogEvent& e : events) events_.push_back(std::move(e));
  note_engine(t_s);
}

LoopResult run_closed_loop(const LoopOptions& options, double duration_s, const TruthSink& sink,
                           bool sink_with_aim, const CommandSink& commands,
                           const RecordSink& record) {
  LoopOptions o = options;
  o.keep_motor_tx = false;
  ClosedLoop loop(o);
  const bool with_aim = sink && sink_with_aim;
  const double window_end = std::min(duration_s, o.world.truth_until_s);
  loop.world().reserve_truth(static_cast<std::size_t>(
      std::max(0.0, window_end - o.world.truth_from_s) / o.world.truth_period_s + 2));
  // The axis drift needs the aim at the true pose, a head aim per sample: taken only in the
  // first and the last tenth of the truth window (its start is known when it starts), and
  // there every kDriftEvery-th sample (on the circle and random, 600 s, that moves the drift
  // by less than 0.001 deg against every sample).
  constexpr std::uint64_t kDriftEvery = 10;
  std::array<double, 3> first_sum{}, last_sum{};
  std::uint64_t first_n = 0, last_n = 0, counted = 0;
  double window_start = -1;
  loop.set_truth_sink(
      [&](const TruthRecord& r) {
        if (sink) sink(r);
        if (!r.counted) return;
        if (window_start < 0) window_start = r.t_s;
        const double tenth = 0.1 * (window_end - window_start);
        const bool first = r.t_s < window_start + tenth, last = r.t_s >= window_end - tenth;
        if ((!first && !last) || (!with_aim && counted++ % kDriftEvery != 0)) return;
        const std::array<double, 3> aim = with_aim ? r.aim_deg : loop.true_aim_deg(r.t_s);
        for (std::size_t i = 0; i < 3; ++i) {
          if (first) first_sum[i] += aim[i] - r.motor_deg[i];
          if (last) last_sum[i] += aim[i] - r.motor_deg[i];
        }
        first_n += first ? 1 : 0;
        last_n += last ? 1 : 0;
      },
      with_aim);
  if (commands) loop.set_command_sink(commands);
  if (record) loop.set_record_sink(record);
  loop.run_until(duration_s);
  loop.finish_record();

  LoopResult r;
  r.world = loop.world().summary();
  for (std::size_t side = 0; side < 2; ++side) r.camera[side] = loop.world().camera_summary(side);
  for (std::size_t i = 0; i < 3; ++i)
    r.axis_drift_deg[i] = (last_n ? last_sum[i] / static_cast<double>(last_n) : 0.0) -
                          (first_n ? first_sum[i] / static_cast<double>(first_n) : 0.0);
  r.host = loop.host();
  r.host.frames_not_taken = r.world.val_frames + r.world.flood_frames -
                            std::min(r.world.val_frames + r.world.flood_frames, r.host.samples);
  r.controller = loop.world().controller().counters();
  r.final_phase = loop.engine().phase();
  const HostCounters& h = r.host;
  r.mean_sample_interval_s =
      h.samples > 1 ? (h.last_sample_s - h.first_sample_s) / static_cast<double>(h.samples - 1)
                    : 0.0;
  r.truth_from_s = loop.world().truth_from_s();
  const control::TimingLearner& learner = loop.engine().stabilizer().timing_learner();
  for (std::size_t i = 0; i < 3; ++i) {
    r.timing[i] = learner.axes[i].estimate();
    r.lag_behind_aim_s[i] = learner.lag_behind_aim[i].lag_s();
  }
  return r;
}

}  // namespace gazed::sim
