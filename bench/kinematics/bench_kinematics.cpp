// Timing of the per-sample kinematics (TR394 7 reports 1.251 ms per Jacobian iteration and
// 0.312 ms per differencing iteration on a Sun 4). Targets (docs/kinematics.md):
//   - aim + Jacobian (HeadModel::aim_and_jacobian) well under 1 us;
//   - the closed form at least 5x faster than central differences (12 aims), same run.
// Inputs cycle through 1024 fixed-seed poses and targets around the TR394 experiments, so
// nothing is constant-folded; every result goes through benchmark::DoNotOptimize.
// After the usual table, a summary compares the medians (or means) of this run and exits 1
// if a target is missed. It uses CPU time: the machine is shared (2 cores, often loaded), and
// wall time counts the time this single-threaded loop spends preempted by other processes.

#include "central_difference.hpp"

#include "gazed/kinematics/head.hpp"

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <iostream>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace {

namespace kin = gazed::kin;

struct Inputs {
  std::vector<kin::Loc> locs;
  std::vector<kin::Vec3> targets;
};

constexpr std::size_t kInputs = 1024;  // a power of two: the index wraps with a mask

const Inputs& inputs() {
  static const Inputs in = [] {
    Inputs v;
    std::mt19937_64 rng(394);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const kin::HeadModel head;
    for (std::size_t i = 0; i < kInputs; ++i) {
      const kin::Loc l = kin::Loc::from_val(1300 + 200 * u(rng), -98 + 200 * u(rng), 780 + 200 * u(rng),
                                            -6.4 + 20 * u(rng), -90 + 10 * u(rng), 10 * u(rng));
      // A target 0.8-2.5 m in front of the head, within about 15 degrees of straight ahead.
      const kin::Vec3 ahead(250 * u(rng), 250 * u(rng), 1650 + 850 * u(rng));
      v.locs.push_back(l);
      v.targets.push_back(head.lab_from_joint6_flange(l) * ahead);
    }
    return v;
  }();
  return in;
}

const kin::HeadModel& model() {
  static const kin::HeadModel head;  // tr394
  return head;
}

void BM_Aim(benchmark::State& state) {
  const Inputs& in = inputs();
  const kin::HeadModel& head = model();
  std::size_t i = 0;
  for (auto _ : state) {
    kin::AimResult r = head.aim(in.locs[i], in.targets[i]);
    benchmark::DoNotOptimize(r);
    i = (i + 1) & (kInputs - 1);
  }
}
BENCHMARK(BM_Aim);

void BM_AimAndJacobian(benchmark::State& state) {
  const Inputs& in = inputs();
  const kin::HeadModel& head = model();
  std::size_t i = 0;
  for (auto _ : state) {
    kin::AimWithJacobian r = head.aim_and_jacobian(in.locs[i], in.targets[i]);
    benchmark::DoNotOptimize(r);
    i = (i + 1) & (kInputs - 1);
  }
}
BENCHMARK(BM_AimAndJacobian);

void BM_CentralDifferenceJacobian(benchmark::State& state) {
  const Inputs& in = inputs();
  const kin::HeadModel& head = model();
  std::size_t i = 0;
  kin::AimJacobian j;
  for (auto _ : state) {
    bool ok = kin::testing::central_difference_jacobian(head, in.locs[i], in.targets[i], j);
    benchmark::DoNotOptimize(ok);
    benchmark::DoNotOptimize(j);
    i = (i + 1) & (kInputs - 1);
  }
}
BENCHMARK(BM_CentralDifferenceJacobian);

/// Both together the differencing way: the aim plus its Jacobian from 12 more aims.
void BM_AimThenCentralDifferenceJacobian(benchmark::State& state) {
  const Inputs& in = inputs();
  const kin::HeadModel& head = model();
  std::size_t i = 0;
  kin::AimJacobian j;
  for (auto _ : state) {
    kin::AimResult r = head.aim(in.locs[i], in.targets[i]);
    bool ok = kin::testing::central_difference_jacobian(head, in.locs[i], in.targets[i], j);
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(ok);
    benchmark::DoNotOptimize(j);
    i = (i + 1) & (kInputs - 1);
  }
}
BENCHMARK(BM_AimThenCentralDifferenceJacobian);

/// The console table, plus each benchmark's CPU time per call (ns) for the summary: the median
/// aggregate when there are repetitions, otherwise the mean of the iteration runs.
class SummaryReporter : public benchmark::ConsoleReporter {
 public:
  explicit SummaryReporter(OutputOptions options) : ConsoleReporter(options) {}

  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.error_occurred) continue;
      const double ns = r.GetAdjustedCPUTime() / benchmark::GetTimeUnitMultiplier(r.time_unit) * 1e9;
      const std::string name = r.run_name.function_name;
      if (r.run_type == Run::RT_Aggregate) {
        if (r.aggregate_name == "median") median_[name] = ns;
      } else {
        iterations_[name].push_back(ns);
      }
    }
  }

  double ns(const std::string& name) const {
    if (const auto m = median_.find(name); m != median_.end()) return m->second;
    const auto it = iterations_.find(name);
    if (it == iterations_.end() || it->second.empty()) return -1;
    double sum = 0;
    for (double v : it->second) sum += v;
    return sum / static_cast<double>(it->second.size());
  }

 private:
  std::map<std::string, double> median_;
  std::map<std::string, std::vector<double>> iterations_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  // Colour only on a terminal (the library's --benchmark_color applies to its own reporter).
  SummaryReporter reporter(isatty(STDOUT_FILENO) != 0 ? benchmark::ConsoleReporter::OO_ColorTabular
                                                      : benchmark::ConsoleReporter::OO_Tabular);
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();

  const double aim = reporter.ns("BM_Aim");
  const double closed = reporter.ns("BM_AimAndJacobian");
  const double cd = reporter.ns("BM_CentralDifferenceJacobian");
  const double aim_cd = reporter.ns("BM_AimThenCentralDifferenceJacobian");
  if (aim < 0 || closed < 0 || cd < 0 || aim_cd < 0) {
    std::cout << std::flush;
    std::printf("\nsummary: not every benchmark ran (a --benchmark_filter?); no targets checked\n");
    return 0;
  }
  const bool fast = closed < 1000.0;
  const double speedup = cd / closed;
  const bool faster = speedup >= 5.0;
  std::cout << std::flush;  // the reporter writes to std::cout; keep the order
  std::printf("\nsummary (CPU time per call, this run: medians over repetitions, else means)\n");
  std::printf("  aim                                      %10.1f ns\n", aim);
  std::printf("  aim + closed-form Jacobian               %10.1f ns   target < 1000 ns: %s\n", closed,
              fast ? "met" : "MISSED");
  std::printf("  central-difference Jacobian (12 aims)    %10.1f ns\n", cd);
  std::printf("  aim + central-difference Jacobian        %10.1f ns\n", aim_cd);
  std::printf("  central differences / closed form        %10.1fx     target >= 5x: %s\n", speedup,
              faster ? "met" : "MISSED");
  std::printf("  (aim + differences) / (aim + closed)     %10.1fx\n", aim_cd / closed);
  std::printf("  TR394 7, Sun 4: 1.251 ms per Jacobian iteration -> %.0fx faster here\n", 1.251e6 / closed);
  return fast && faster ? 0 : 1;
}
