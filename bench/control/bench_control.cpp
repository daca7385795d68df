// One control step (history update + estimate + aim + Jacobian + PID) per method, against the
// bare aim-and-Jacobian of the kinematics as the baseline measured in the same run; and an
// hour of simulated 20 Hz closed loop (gazed's Engine against the simulated devices).
//
//   build/<dir>/bench/control/bench_control --benchmark_repetitions=5
//   --benchmark_report_aggregates_only=true
#include "gazed/control/stabilizer.hpp"
#include "gazed/engine/config_binding.hpp"
#include "gazed/sim/closed_loop.hpp"
#include "gazed/sim/world_config.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

namespace {

using namespace gazed;

const kin::Vec3 kTarget(2140, -170, 805);

/// TR394 7's circle sampled at robotalk's 38.5 ms: one period's worth of locations.
std::vector<kin::Loc> circle_samples() {
  std::vector<kin::Loc> v;
  const double w = 2 * kin::kPi / 10.9;
  for (int i = 0; i < 283; ++i) {
    const double t = 0.0385 * i;
    v.push_back(kin::Loc::from_val(1300, -98 + 150 * std::cos(w * t), 780 + 150 * std::sin(w * t),
                                   -6.4, -90, 0));
  }
  return v;
}

void BM_AimAndJacobianBaseline(benchmark::State& state) {
  const kin::HeadModel head;
  const std::vector<kin::Loc> locs = circle_samples();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(head.aim_and_jacobian(locs[i], kTarget));
    i = i + 1 == locs.size() ? 0 : i + 1;
  }
}
BENCHMARK(BM_AimAndJacobianBaseline);

void BM_Step(benchmark::State& state) {
  const auto method = static_cast<control::Method>(state.range(0));
  const kin::HeadModel head;
  control::StabilizerConfig cfg = engine::stabilizer_config(config::defaults());  // gazed's
  cfg.method = method;
  cfg.send_every = 1;  // the PID and the limits run on every step
  control::Stabilizer stab(head, cfg);
  const std::vector<kin::Loc> locs = circle_samples();
  stab.set_motor_angles(head.aim(locs[0], kTarget).angles, 0.0);
  stab.set_target(kTarget, kin::Vec3::Zero(), 0.0);
  double t = 0;
  std::size_t i = 0;
  for (auto _ : state) {
    t += 0.0385;
    const control::StepResult& r = stab.step(control::PoseSample{t, 0.0385, locs[i]}, t + 0.0002);
    benchmark::DoNotOptimize(r.axes[0].velocity_rad_s);
    i = i + 1 == locs.size() ? 0 : i + 1;
  }
  state.SetLabel(control::to_string(method));
}
BENCHMARK(BM_Step)->Arg(0)->Arg(1)->Arg(2);

void BM_ClosedLoopHourAt20Hz(benchmark::State& state) {
  // robotalk frames of ~37 bytes at 9600 baud (38.5 ms) plus VAL's 11.5 ms between frames:
  // 20 samples a second; the ground truth every millisecond. The host is gazed's Engine on
  // gazed's defaults (sim/loop/, the closed loop), as gazesim runs it.
  sim::LoopOptions o = sim::simulation_options(config::defaults(), kin::HeadGeometry{});
  o.world.val.frame_gap_s = 0.0115;
  for (auto _ : state) {
    const sim::LoopResult r = sim::run_closed_loop(o, 3600.0);
    benchmark::DoNotOptimize(r.world.rms_deg);
    state.counters["samples"] = static_cast<double>(r.host.samples);
    state.counters["rms_deg"] = r.world.rms_deg;
  }
}
BENCHMARK(BM_ClosedLoopHourAt20Hz)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
