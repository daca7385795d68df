// The Stabilizer as a unit: configuration errors, statuses, limits under random input,
// bumpless switching, determinism, the PID methods' steady state, and the predictive method's
// feed-forward. A lagged AxisModel per axis stands in for the motors.
#include "gazed/control/stabilizer.hpp"

#include "shipped.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

namespace gazed::control {
namespace {

using test::shipped_config;

const kin::Vec3 kTarget(2140, -170, 805);  // TR394 7

kin::Loc circle(double t) {
  const double w = 2.0 * kin::kPi / 10.9;
  return kin::Loc::from_val(1300, -98 + 150 * std::cos(w * t), 780 + 150 * std::sin(w * t), -6.4,
                            -90, 0);
}

struct Harness {
  kin::HeadModel head;
  Stabilizer stab;
  std::array<AxisModel, 3> plant;
  double t = 0;
  int n = 0;

  explicit Harness(const StabilizerConfig& cfg = shipped_config(),
                   const kin::Loc& start = circle(0.0))
      : stab(head, cfg),
        plant{AxisModel(cfg.motor_lag_s, -10, 10), AxisModel(cfg.motor_lag_s, -10, 10),
              AxisModel(cfg.motor_lag_s, -10, 10)} {
    const kin::AimResult a = head.aim(start, kTarget);
    const kin::HeadAngles h = a.ok() ? a.angles : kin::HeadAngles{};
    stab.set_motor_angles(h, 0.0);
    for (std::size_t i = 0; i < 3; ++i) plant[i].reset(0.0, to_array(h)[i]);
    stab.set_target(kTarget, kin::Vec3::Zero(), 0.0);
  }
  const StepResult& feed(const kin::Loc& loc, double dt = 0.0385, double age = 0.0385) {
    t += dt;
    const StepResult& r = stab.step(PoseSample{t, age, loc}, t + 0.0002);
    for (std::size_t i = 0; i < 3; ++i)
      if (r.axes[i].send) plant[i].command(r.t_effect_s[i], r.axes[i].velocity_rad_s);
    // A read-back of one axis per sample, as the simulator's host does.
    const std::size_t k = static_cast<std::size_t>(n++ % 3);
    stab.observe_motor_angle(static_cast<Axis>(k), plant[k].angle_at(t), t);
    return r;
  }
  /// The arm on the circle sampled every 38.5 ms for `seconds`.
  void run_circle(double seconds) {
    const double end = t + seconds;
    while (t < end) feed(circle(t + 0.0385));
  }
};

TEST(StabilizerConfig, ErrorsNameTheField) {
  const StabilizerConfig shipped = shipped_config();
  StabilizerConfig c = shipped;
  EXPECT_TRUE(check_config(c).ok());
  c.window = 0;
  EXPECT_STREQ(check_config(c).field, "window");
  c = shipped;
  c.send_every = 0;
  EXPECT_STREQ(check_config(c).field, "send_every");
  c = shipped;
  c.tilt_pid.c = 1.0;
  EXPECT_STREQ(check_config(c).field, "tilt_pid");
  c = shipped;
  c.predictive.position = AbgGains{0.5, 3.9, 0.2};
  EXPECT_STREQ(check_config(c).field, "predictive.position");
  c = shipped;
  c.pan_limits.min_rad = c.pan_limits.max_rad;
  EXPECT_STREQ(check_config(c).field, "pan_limits");
  c = shipped;
  c.motor_delay_s = -0.001;
  EXPECT_STREQ(check_config(c).field, "motor_delay_s");
  c = shipped;
  c.history_capacity = c.window;
  EXPECT_STREQ(check_config(c).field, "history_capacity");
}

TEST(Stabilizer, AnInvalidConfigurationNeverSends) {
  StabilizerConfig c = shipped_config();
  c.window = 0;
  Harness h(c);
  for (int i = 0; i < 20; ++i) {
    const StepResult& r = h.feed(circle(h.t));
    EXPECT_EQ(r.status, Status::invalid_config);
    EXPECT_FALSE(r.any_send());
  }
}

TEST(Stabilizer, NothingIsSentBeforeTheAnglesAreKnown) {
  const kin::HeadModel head;
  Stabilizer s(head, shipped_config());
  s.set_target(kTarget, kin::Vec3::Zero(), 0.0);
  for (int i = 1; i < 10; ++i) {
    const StepResult& r = s.step(PoseSample{0.04 * i, 0.0385, circle(0.04 * i)}, 0.04 * i);
    EXPECT_EQ(r.status, Status::motors_unknown);
    EXPECT_FALSE(r.any_send());
  }
  s.observe_motor_angle(Axis::tilt, 0.0, 0.4);
  s.observe_motor_angle(Axis::left, 0.0, 0.4);
  EXPECT_EQ(s.step(PoseSample{0.5, 0.0385, circle(0.5)}, 0.5).status, Status::motors_unknown);
  s.observe_motor_angle(Axis::right, 0.0, 0.5);
  EXPECT_NE(s.step(PoseSample{0.6, 0.0385, circle(0.6)}, 0.6).status, Status::motors_unknown);
}

TEST(Stabilizer, WithoutATargetItSaysSo) {
  Harness h;
  h.stab.clear_target();
  EXPECT_EQ(h.feed(circle(0.04)).status, Status::no_target);
}

TEST(Stabilizer, BadSamplesAreIgnored) {
  Harness h;
  h.feed(circle(0.04));
  h.feed(circle(0.08));
  const std::size_t n = h.stab.history().size();
  kin::Loc bad = circle(0.1);
  bad.y = NAN;
  EXPECT_EQ(h.stab.step(PoseSample{1.0, 0.0385, bad}, 1.0).status, Status::bad_sample);
  EXPECT_EQ(h.stab.step(PoseSample{0.01, 0.0385, circle(0.0)}, 1.0).status,
            Status::bad_sample);  // older
  EXPECT_EQ(h.stab.step(PoseSample{1.0, -0.1, circle(0.0)}, 1.0).status, Status::bad_sample);
  EXPECT_EQ(h.stab.step(PoseSample{INFINITY, 0.0, circle(0.0)}, 1.0).status, Status::bad_sample);
  EXPECT_EQ(h.stab.history().size(), n);
}

TEST(Stabilizer, NothingNonFiniteOrBeyondTheLimitsLeavesUnderRandomInput) {
  // Wild locations (some not finite), targets anywhere, method switches, holds: every command
  // is finite and within the velocity bound, successive commands of an axis differ by no more
  // than the acceleration bound allows, and the motors never leave the angle range.
  StabilizerConfig cfg = shipped_config();
  Harness h(cfg);
  std::mt19937_64 gen(99);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::array<double, 3> last_v{}, last_t{};
  std::array<bool, 3> sent{};
  const AxisLimits* lim[3] = {&cfg.tilt_limits, &cfg.pan_limits, &cfg.pan_limits};
  double worst_excess = 0;
  for (int i = 0; i < 20000; ++i) {
    if (i % 500 == 0)
      h.stab.set_method(static_cast<Method>(static_cast<int>((u(gen) + 1.0) * 1.5)));
    if (i % 300 == 0) {
      const kin::Vec3 target(2000 + 3000 * u(gen), 2000 * u(gen), 800 + 1500 * u(gen));
      h.stab.set_target(target, kin::Vec3(200 * u(gen), 200 * u(gen), 0), h.t);
    }
    if (i % 700 == 0) h.stab.hold();
    if (i % 700 == 50) h.stab.resume();
    kin::Loc loc =
        kin::Loc::from_val(1300 + 400 * u(gen) * (i % 7 == 0), -98 + 300 * std::sin(0.01 * i),
                           780 + 300 * std::cos(0.013 * i), -6.4 + 60 * std::sin(0.002 * i),
                           -90 + 40 * u(gen) * (i % 11 == 0), 30 * u(gen) * (i % 5 == 0));
    if (i % 97 == 0) loc.z = NAN;
    if (i % 89 == 0) loc.x = 1e300;
    const StepResult& r = h.feed(loc, 0.02 + 0.04 * std::fabs(u(gen)));
    for (std::size_t k = 0; k < 3; ++k) {
      const AxisCommand& c = r.axes[k];
      ASSERT_TRUE(std::isfinite(c.velocity_rad_s) && std::isfinite(c.velocity_dps));
      if (!c.send) continue;
      EXPECT_LE(std::fabs(c.velocity_rad_s), lim[k]->max_velocity_rad_s + 1e-12);
      if (sent[k]) {
        const double dt = h.t + 0.0002 - last_t[k];
        // rounding to 0.001 °/s may add half a unit
        EXPECT_LE(std::fabs(c.velocity_rad_s - last_v[k]),
                  lim[k]->max_acceleration_rad_s2 * dt + kin::deg_to_rad(0.001))
            << "axis " << k << " sample " << i;
      }
      sent[k] = true;
      last_v[k] = c.velocity_rad_s;
      last_t[k] = h.t + 0.0002;
    }
    for (std::size_t k = 0; k < 3; ++k) {
      const double a = h.plant[k].angle_at(h.t);
      worst_excess = std::max({worst_excess, a - lim[k]->max_rad, lim[k]->min_rad - a});
    }
  }
  EXPECT_LE(worst_excess, kin::deg_to_rad(0.05))
      << "the range was left by " << kin::rad_to_deg(worst_excess) << "°";
}

/// The largest change between successive sent commands of any axis over a run; optionally
/// each sample's largest change and each sample's largest distance from the starting commands.
double largest_step(Harness& h, double seconds, std::vector<double>* at_sample = nullptr,
                    std::vector<double>* excursion = nullptr) {
  std::array<double, 3> last{}, start{};
  for (std::size_t k = 0; k < 3; ++k)
    last[k] = start[k] = h.stab.axis_model(static_cast<Axis>(k)).commanded();
  double worst = 0;
  const double end = h.t + seconds;
  while (h.t < end) {
    const StepResult& r = h.feed(circle(h.t + 0.0385));
    double step = 0, away = 0;
    for (std::size_t k = 0; k < 3; ++k) {
      if (r.axes[k].send) {
        step = std::max(step, std::fabs(r.axes[k].velocity_rad_s - last[k]));
        last[k] = r.axes[k].velocity_rad_s;
      }
      away = std::max(away, std::fabs(last[k] - start[k]));
    }
    if (at_sample) at_sample->push_back(step);
    if (excursion) excursion->push_back(away);
    worst = std::max(worst, step);
  }
  return worst;
}

TEST(Stabilizer, MethodSwitchesAreBumpless) {
  // At the switch the command changes no more than it does from sample to sample of the
  // method it leaves or of the one it enters; afterwards it moves to the new method's command
  // over several commands (bumpless transfer), never by one jump carrying the change.
  const Method methods[] = {Method::predictive, Method::differencing, Method::jacobian};
  for (Method from : methods) {
    for (Method to : methods) {
      if (from == to) continue;
      StabilizerConfig cfg = shipped_config();
      cfg.method = from;
      cfg.bumpless_tau_s = 0.3;  // the bound below is worked for this time constant
      StabilizerConfig cfg_to = cfg;
      cfg_to.method = to;
      Harness ref_from(cfg), ref_to(cfg_to);
      ref_from.run_circle(6.0);
      ref_to.run_circle(6.0);
      const double normal = std::max(largest_step(ref_from, 3.0), largest_step(ref_to, 3.0));
      Harness h(cfg);
      h.run_circle(6.0);
      h.stab.set_method(to);
      std::vector<double> steps, excursion;
      largest_step(h, 1.0, &steps, &excursion);
      double total = 0;
      for (double e : excursion) total = std::max(total, e);
      EXPECT_EQ(h.stab.method(), to);
      const std::string what = std::string(to_string(from)) + " -> " + to_string(to);
      EXPECT_LE(steps.front(), normal * 1.5 + 1e-6)
          << what << ": " << steps.front() << " vs " << normal;
      double after = 0;
      for (double s : steps) after = std::max(after, s);
      // The transfer is exponential (bumpless_tau_s = 0.3 s): one command covers at most
      // 1 - e^(-h / 0.3) of the gap, h the send interval (the PID methods: 0.154 s, 40%;
      // predictive: every 0.0385 s sample, 12%), plus what the new method's own command does
      // meanwhile: the PID methods' smoothed rate 20% of the gap; predictive's angle feedback
      // takes feedback_gain_per_s * h of the error it inherits (15/s: 58%). A jump would cover
      // all of it at once.
      const double interval_s = to == Method::predictive ? 0.0385 : 0.154;
      const double own =
          to == Method::predictive ? cfg.predictive.feedback_gain_per_s * interval_s : 0.2;
      const double share = 1.0 - std::exp(-interval_s / cfg.bumpless_tau_s) + own;
      EXPECT_LE(after, std::max(1.5 * normal, share * total) + 1e-6)
          << what << ": " << after << " of " << total;
    }
  }
}

TEST(Stabilizer, SameInputSameOutputBitForBit) {
  Harness a, b;
  for (int i = 0; i < 2000; ++i) {
    if (i == 700) {
      a.stab.set_method(Method::jacobian);
      b.stab.set_method(Method::jacobian);
    }
    const kin::Loc loc = circle(0.0385 * (i + 1));
    const StepResult ra = a.feed(loc);
    const StepResult& rb = b.feed(loc);
    for (std::size_t k = 0; k < 3; ++k) {
      ASSERT_EQ(std::memcmp(&ra.axes[k].velocity_rad_s, &rb.axes[k].velocity_rad_s, sizeof(double)),
                0);
      ASSERT_EQ(ra.axes[k].send, rb.axes[k].send);
    }
  }
}

TEST(Stabilizer, HoldStopsTheHeadAndResumeRestarts) {
  Harness h;
  h.run_circle(3.0);
  h.stab.hold();
  double previous = std::fabs(h.stab.axis_model(Axis::tilt).commanded());
  ASSERT_GT(previous, 0.0);
  for (int i = 0; i < 40; ++i) {
    const StepResult& r = h.feed(circle(h.t + 0.0385));
    EXPECT_EQ(r.status, Status::holding);
    const double v = std::fabs(h.stab.axis_model(Axis::tilt).commanded());
    EXPECT_LE(v, previous);
    previous = v;
  }
  for (std::size_t k = 0; k < 3; ++k)
    EXPECT_EQ(h.stab.axis_model(static_cast<Axis>(k)).commanded(), 0.0);
  h.stab.resume();
  EXPECT_EQ(h.feed(circle(h.t + 0.0385)).status, Status::ok);
}

TEST(Stabilizer, AnUnreachableTargetHoldsTheHeadAndSaysSo) {
  Harness h;
  h.run_circle(3.0);
  h.stab.set_target(kin::Vec3(-2000, -170, 805), kin::Vec3::Zero(), h.t);  // behind the head
  StepResult r;
  for (int i = 0; i < 40; ++i) r = h.feed(circle(h.t + 0.0385));
  EXPECT_EQ(r.status, Status::target_unreachable);
  EXPECT_EQ(r.aim_status, kin::AimStatus::behind_head);
  for (std::size_t k = 0; k < 3; ++k)
    EXPECT_EQ(h.stab.axis_model(static_cast<Axis>(k)).commanded(), 0.0);
  // A target beside the head, reachable in geometry but beyond the pan range.
  h.stab.set_target(kin::Vec3(1400, -2000, 805), kin::Vec3::Zero(), h.t);
  EXPECT_EQ(h.feed(circle(h.t + 0.0385)).status, Status::target_unreachable);
  h.stab.set_target(kTarget, kin::Vec3::Zero(), h.t);
  EXPECT_EQ(h.feed(circle(h.t + 0.0385)).status, Status::ok);
}

TEST(Stabilizer, AStaleStreamStopsTheHead) {
  Harness h;
  h.run_circle(3.0);
  const double last = h.t;
  EXPECT_FALSE(h.stab.tick(last + 0.1).any_send());
  const StepResult& r = h.stab.tick(last + 0.3);
  EXPECT_EQ(r.status, Status::no_data);
  double v = 1;
  for (int i = 0; i < 100; ++i) {
    const StepResult& s = h.stab.tick(last + 0.3 + 0.04 * i);
    v = std::fabs(s.axes[0].velocity_rad_s);
  }
  EXPECT_EQ(v, 0.0);
}

TEST(Stabilizer, DifferencingSettlesToThePidsStaticGain) {
  // TR394 8's sweep: a nearly constant pan rate of 0.1 rad/s. With e_n the differenced rate,
  // the command settles at Kg (Kp + Ki / (1 - c)) e = 0.58 (1 + 0.1 / 0.54) e for the pans.
  StabilizerConfig cfg = shipped_config();
  cfg.method = Method::differencing;
  cfg.send_every = 1;
  const kin::Vec3 target(11300, -82.55, 1214.3);
  auto sweep = [](double t) { return kin::Loc::from_val(1300, 100.0 * t, 1000, -6.4, -90, 0); };
  kin::HeadModel head;
  Stabilizer s(head, cfg);
  s.set_motor_angles(head.aim(sweep(0), target).angles, 0);
  s.set_target(target, kin::Vec3::Zero(), 0);
  StepResult r;
  for (int i = 1; i <= 200; ++i) r = s.step(PoseSample{0.04 * i, 0.0, sweep(0.04 * i)}, 0.04 * i);
  const double h = 0.2;  // the aim rate by a central difference over the differencing window
  const double rate = (head.aim(sweep(0.04 * 200), target).angles.pan_left -
                       head.aim(sweep(0.04 * 200 - 2 * h), target).angles.pan_left) /
                      (2 * h);
  EXPECT_NEAR(r.axes[1].velocity_rad_s, 0.58 * (1.0 + 0.1 / 0.54) * rate,
              2e-4 * std::fabs(rate) + 2e-5);
}

TEST(Stabilizer, PidMethodsSendEveryNthSample) {
  StabilizerConfig cfg = shipped_config();
  cfg.method = Method::differencing;
  Harness h(cfg);
  ASSERT_EQ(cfg.send_every, 4);  // TR394 6.2's threshold, the shipped default
  std::vector<int> sends;
  for (int i = 0; i < 24; ++i) {
    const StepResult& r = h.feed(circle(h.t + 0.0385));
    if (!r.any_send()) continue;
    sends.push_back(i);
    if (i == 0) {
      // One pose, nothing to difference: an inactive step, which sends a stop.
      EXPECT_EQ(r.status, Status::warming_up);
      for (const AxisCommand& a : r.axes) EXPECT_EQ(a.velocity_rad_s, 0.0);
    }
  }
  // Sample 0 warms up (the stop above); the PID then iterates, and a command goes out, on the
  // method's samples 1, 1 + N, 1 + 2N, ... (sample i is the method's sample i + 1): 4, 8, .. 20.
  std::vector<int> expected{0};
  for (int i = cfg.send_every; i < 24; i += cfg.send_every) expected.push_back(i);
  EXPECT_EQ(sends, expected);
}

TEST(Stabilizer, PredictiveFeedsForwardTheAimRate) {
  // Constant translation (TR394 8 sweep, 500 mm/s): after settling, each pan command is the
  // pan rate where it takes effect, and the motors stay on the aim.
  const kin::Vec3 target(11300, -82.55, 1214.3);
  auto sweep = [](double t) { return kin::Loc::from_val(1300, 500.0 * t, 1000, -6.4, -90, 0); };
  StabilizerConfig cfg = shipped_config();
  kin::HeadModel head;
  Stabilizer s(head, cfg);
  AxisModel plant(cfg.motor_lag_s, -10, 10);
  plant.reset(0.0, head.aim(sweep(0), target).angles.pan_left);
  s.set_motor_angles(head.aim(sweep(0), target).angles, 0);
  s.set_target(target, kin::Vec3::Zero(), 0);
  StepResult r;
  for (int i = 1; i <= 100; ++i) {
    const double t = 0.0385 * i;
    r = s.step(PoseSample{t, 0.0385, sweep(t - 0.0385)}, t);
    if (r.axes[1].send) plant.command(r.t_effect_s[1], r.axes[1].velocity_rad_s);
  }
  const double te = r.t_effect_s[1], h = 1e-4;
  const double rate = (head.aim(sweep(te + h), target).angles.pan_left -
                       head.aim(sweep(te - h), target).angles.pan_left) /
                      (2 * h);
  EXPECT_NEAR(r.axes[1].velocity_rad_s, rate, 1e-3 * std::fabs(rate));
  EXPECT_NEAR(plant.angle_at(te), head.aim(sweep(te), target).angles.pan_left,
              kin::deg_to_rad(0.01));
}

TEST(Stabilizer, AMovingTargetIsFollowed) {
  // Head still, target moving at 40 mm/s across: the pan command is the pan rate the target's
  // motion makes.
  const kin::Loc still = kin::Loc::from_val(1300, -98, 780, -6.4, -90, 0);
  const kin::Vec3 v(0, 40, 0);
  kin::HeadModel head;
  Stabilizer s(head, shipped_config());
  s.set_motor_angles(head.aim(still, kTarget).angles, 0);
  s.set_target(kTarget, v, 0.0);
  StepResult r;
  for (int i = 1; i <= 100; ++i) r = s.step(PoseSample{0.0385 * i, 0.0385, still}, 0.0385 * i);
  const double te = r.t_effect_s[1], h = 1e-3;
  const double rate = (head.aim(still, kTarget + v * (te + h)).angles.pan_left -
                       head.aim(still, kTarget + v * (te - h)).angles.pan_left) /
                      (2 * h);
  EXPECT_NEAR(r.axes[1].velocity_rad_s, rate, 2e-3 * std::fabs(rate) + 2e-5);
}

}  // namespace
}  // namespace gazed::control

namespace gazed::control {
namespace {

// reconfigure(): TR394 8's sweep (a nearly constant pan rate), differencing, a command every
// sample. The PID input e_n is TR394 5 eq. 6's differenced aim, computed here from the aims
// themselves; the PID outputs are worked from the report's formula
//   m_n = Kg (Kp e_n + Ki I_n + Kd (e_n - e_(n-1)) / dt),  I_n = c I_(n-1) + e_n.
struct Sweep {
  const kin::Vec3 target{11300, -82.55, 1214.3};
  kin::HeadModel head;
  static kin::Loc at(double t) { return kin::Loc::from_val(1300, 100.0 * t, 1000, -6.4, -90, 0); }
  static double t_of(int i) { return 0.04 * i; }
  double pan(int i) const { return head.aim(at(t_of(i)), target).angles.pan_left; }
  /// e_i: the left pan's aim differenced over the 10-sample window (TR394 6.2).
  double e(int i) const { return (pan(i) - pan(i - 10)) / (t_of(i) - t_of(i - 10)); }
  /// I_n = sum_k c^(n-k) e_k from the first full window on (older terms are below 1e-40).
  double decayed_sum(int n, double c) const {
    double sum = 0;
    for (int k = 11; k <= n; ++k) sum = c * sum + e(k);
    return sum;
  }
  static StabilizerConfig config() {
    StabilizerConfig cfg = shipped_config();
    cfg.method = Method::differencing;
    cfg.send_every = 1;
    return cfg;
  }
};

const PidGains kNewPan{2.0, 0.3, 0.2, 0.2, 0.8};

TEST(StabilizerReconfigure, NewPidGainsActOnTheKeptPidStateAsTheFormulaSays) {
  const Sweep w;
  StabilizerConfig cfg = Sweep::config();
  cfg.bumpless_tau_s = 0;  // no transfer: the raw PID output
  Stabilizer s(w.head, cfg);
  s.set_motor_angles(w.head.aim(Sweep::at(0), w.target).angles, 0);
  s.set_target(w.target, kin::Vec3::Zero(), 0);
  const int n = 200;
  for (int i = 1; i <= n; ++i)
    s.step(PoseSample{Sweep::t_of(i), 0.0, Sweep::at(Sweep::t_of(i))}, Sweep::t_of(i));
  const PidGains old = cfg.pan_pid;
  EXPECT_NEAR(s.last().desired_rad_s[1],
              old.kg * (old.kp * w.e(n) + old.ki * w.decayed_sum(n, old.c) +
                        old.kd * (w.e(n) - w.e(n - 1)) / (Sweep::t_of(n) - Sweep::t_of(n - 1))),
              1e-9);
  StabilizerConfig next = cfg;
  next.pan_pid = kNewPan;
  ASSERT_TRUE(s.reconfigure(next).ok());
  EXPECT_EQ(s.config().pan_pid.kp, 2.0);
  const StepResult& r = s.step(PoseSample{Sweep::t_of(n + 1), 0.0, Sweep::at(Sweep::t_of(n + 1))},
                               Sweep::t_of(n + 1));
  // The new gains on the old state: I_(n+1) = c' I_n + e_(n+1), the derivative from e_n.
  const PidGains g = kNewPan;
  const double e1 = w.e(n + 1);
  const double i1 = g.c * w.decayed_sum(n, old.c) + e1;
  const double m1 =
      g.kg * (g.kp * e1 + g.ki * i1 + g.kd * (e1 - w.e(n)) / (Sweep::t_of(n + 1) - Sweep::t_of(n)));
  EXPECT_NEAR(r.desired_rad_s[1], m1, 1e-9);
  // A reset PID would give Kg' (Kp' + Ki') e: far from it, so the check above tells them apart.
  EXPECT_GT(std::fabs(m1 - g.kg * (g.kp + g.ki) * e1), 1e-3 * std::fabs(e1));
  // The tilt's gains did not change: its output is still the old formula's.
  const PidGains tg = cfg.tilt_pid;
  EXPECT_EQ(s.config().tilt_pid.kp, tg.kp);
}

TEST(StabilizerReconfigure, TheCommandIsContinuousAcrossTheSwapAndSettlesOnTheNewGains) {
  const Sweep w;
  auto run = [&](double tau_s, std::vector<double>& v) {
    StabilizerConfig cfg = Sweep::config();
    cfg.bumpless_tau_s = tau_s;
    Stabilizer s(w.head, cfg);
    s.set_motor_angles(w.head.aim(Sweep::at(0), w.target).angles, 0);
    s.set_target(w.target, kin::Vec3::Zero(), 0);
    for (int i = 1; i <= 400; ++i) {
      if (i == 201) {
        StabilizerConfig next = cfg;
        next.pan_pid = kNewPan;
        EXPECT_TRUE(s.reconfigure(next).ok());
      }
      v.push_back(s.step(PoseSample{Sweep::t_of(i), 0.0, Sweep::at(Sweep::t_of(i))}, Sweep::t_of(i))
                      .axes[1]
                      .velocity_rad_s);
    }
  };
  std::vector<double> bumpless, raw;
  run(0.3, bumpless);
  run(0.0, raw);
  double steady = 0;  // the largest sample-to-sample change over the 2 s before the swap
  for (std::size_t k = 150; k < 200; ++k)
    steady = std::max(steady, std::fabs(bumpless[k] - bumpless[k - 1]));
  const double wire = kin::deg_to_rad(0.001);  // one step of the wire's rounding
  const double swap_step = std::fabs(bumpless[200] - bumpless[199]);
  const double raw_step = std::fabs(raw[200] - raw[199]);
  EXPECT_LE(swap_step, steady + wire) << swap_step << " vs steady " << steady;
  // Without the transfer the new gains jump the command at once: the check above can fail.
  EXPECT_GT(raw_step, 20 * (steady + wire)) << raw_step;
  // Every step after the swap covers at most 1 - e^(-0.04 / 0.3) = 12.5% of the gap between
  // the old and the new gains' commands (plus the sweep's own change).
  const double gap = std::fabs(raw[200] - bumpless[199]);
  for (std::size_t k = 201; k < 260; ++k)
    EXPECT_LE(std::fabs(bumpless[k] - bumpless[k - 1]), 0.125 * gap + steady + wire) << k;
  // 8 s later (27 tau) the command is the new gains' steady output, Kg' (Kp' + Ki' / (1 - c')) e.
  const int n = 400;
  const double settled =
      kNewPan.kg * (kNewPan.kp * w.e(n) + kNewPan.ki * w.decayed_sum(n, kNewPan.c) +
                    kNewPan.kd * (w.e(n) - w.e(n - 1)) / 0.04);
  EXPECT_NEAR(bumpless.back(), settled, wire);
  EXPECT_NEAR(raw.back(), settled, wire);
}

TEST(StabilizerReconfigure, AnInvalidConfigurationIsRefusedAndChangesNothing) {
  Harness h;
  h.run_circle(2.0);
  StabilizerConfig bad = h.stab.config();
  bad.tilt_pid.c = 1.5;
  const ConfigError e = h.stab.reconfigure(bad);
  EXPECT_STREQ(e.field, "tilt_pid");
  EXPECT_EQ(h.stab.config().tilt_pid, shipped_config().tilt_pid);
  EXPECT_TRUE(h.stab.config_error().ok());
  EXPECT_EQ(h.feed(circle(h.t + 0.0385)).status, Status::ok);
}

TEST(StabilizerReconfigure, AModeAndWindowChangeKeepTheHistoryAndSwitchBumplessly) {
  Harness h;
  h.run_circle(4.0);
  const std::size_t held = h.stab.history().size();
  StabilizerConfig next = h.stab.config();
  next.method = Method::jacobian;
  next.window = 300;  // more than the ring (256) holds: it grows, keeping every sample
  next.history_capacity = 608;
  ASSERT_TRUE(h.stab.reconfigure(next).ok());
  EXPECT_EQ(h.stab.history().size(), held);
  EXPECT_EQ(h.stab.history().capacity(), 608u);
  const double before = h.stab.axis_model(Axis::left).commanded();
  const StepResult& r = h.feed(circle(h.t + 0.0385));
  EXPECT_EQ(r.method, Method::jacobian);
  EXPECT_EQ(r.status, Status::ok);
  EXPECT_NEAR(r.axes[1].velocity_rad_s, before, kin::deg_to_rad(0.3));
}

}  // namespace
}  // namespace gazed::control
