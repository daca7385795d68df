// gazesim --timing-table (issue 16, docs/stabilization.md "Timing, learned"): worlds whose dead
// time and lag gazed's default configuration does not know, each run three times: gazed as
// configured, gazed learning its timing (motors.timing learned), and gazed configured with the
// world's true values (the matched run). Then the drifting world (a motor warming up) against
// the matched run of each 10 s window. The true values are the world's: an independent truth
// for the identified ones.

#include "timing_table.hpp"

#include "gazed/sim/closed_loop.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace gazesim {

namespace {

using namespace gazed;

constexpr double kSettleS = 10.0;  // the bounds hold after the first 10 s
constexpr double kWindowS = 10.0;

struct Outcome {
  std::vector<double> sum_sq;  // per 10 s window
  std::vector<std::uint64_t> n;
  double late_sum_sq = 0;  // after kSettleS
  std::uint64_t late_n = 0;
  sim::LoopResult result;
  double window_rms(std::size_t w) const {
    return w < n.size() && n[w] > 0 ? std::sqrt(sum_sq[w] / static_cast<double>(n[w]))
                                    : std::nan("");
  }
  double late_rms() const {
    return late_n ? std::sqrt(late_sum_sq / static_cast<double>(late_n)) : std::nan("");
  }
};

/// One run of `base` with the world's and gazed's timing as given; nullopt after printing why.
std::optional<Outcome> run_one(Options o, const std::string& timing, double world_dead_ms,
                               double world_lag_ms, std::optional<double> model_dead_ms,
                               std::optional<double> model_lag_ms) {
  o.timing = timing;
  o.motor_dead_time_ms = world_dead_ms;
  o.motor_lag_ms = world_lag_ms;
  if (model_dead_ms) o.model_dead_time_ms = model_dead_ms;
  if (model_lag_ms) o.model_lag_ms = model_lag_ms;
  std::string error;
  const auto run = make_run(o, error);
  if (!run) {
    std::fprintf(stderr, "gazesim: %s\n", error.c_str());
    return std::nullopt;
  }
  Outcome out;
  const std::size_t windows = static_cast<std::size_t>(std::ceil(run->duration_s / kWindowS));
  out.sum_sq.assign(windows, 0.0);
  out.n.assign(windows, 0);
  const sim::TruthSink sink = [&out, windows](const sim::TruthRecord& r) {
    if (!r.counted) return;
    const double sq = 0.5 * (r.error_deg[0] * r.error_deg[0] + r.error_deg[1] * r.error_deg[1]);
    const std::size_t w = std::min(windows - 1, static_cast<std::size_t>(r.t_s / kWindowS));
    out.sum_sq[w] += sq;
    ++out.n[w];
    if (r.t_s >= kSettleS) {
      out.late_sum_sq += sq;
      ++out.late_n;
    }
  };
  out.result = sim::run_closed_loop(run->loop, run->duration_s, sink);
  return out;
}

/// The identified values against the truth: the worst axis's errors, and whether every axis is
/// within 2 ms and 20 % and its reported two sigma covers the truth.
struct Check {
  double dead_err_ms = 0, lag_err_pct = 0;
  double sigma_dead_ms = 0, sigma_lag_ms = 0;  // the largest reported
  bool within = true, covered = true;
};

Check check(const sim::LoopResult& r, double dead_ms, double lag_ms) {
  Check c;
  for (const control::TimingEstimate& e : r.timing) {
    const double de = e.dead_time_s * 1e3 - dead_ms, le = e.lag_s * 1e3 - lag_ms;
    c.dead_err_ms = std::max(c.dead_err_ms, std::fabs(de));
    c.lag_err_pct = std::max(c.lag_err_pct, 100.0 * std::fabs(le) / lag_ms);
    c.sigma_dead_ms = std::max(c.sigma_dead_ms, e.sigma_dead_time_s * 1e3);
    c.sigma_lag_ms = std::max(c.sigma_lag_ms, e.sigma_lag_s * 1e3);
    c.within = c.within && std::fabs(de) <= 2.0 && std::fabs(le) <= 0.2 * lag_ms;
    c.covered = c.covered && std::fabs(de) <= 2.0 * e.sigma_dead_time_s * 1e3 &&
                std::fabs(le) <= 2.0 * e.sigma_lag_s * 1e3;
  }
  return c;
}

const char* mark(bool ok) { return ok ? "yes" : "**no**"; }

}  // namespace

int run_timing_table(const Options& options) {
  const double deads[] = {0, 10, 25, 40};
  const double lags[] = {5, 20, 40};
  bool all = true;
  std::printf("%s, %.0f s, seed %lld; rms after the first %.0f s, ° (both cameras)\n\n",
              options.scenario ? options.scenario->c_str() : "circle", options.duration_s,
              static_cast<long long>(options.seed.value_or(1)), kSettleS);
  std::printf(
      "| world dead ms | world lag ms | configured | learned | matched | learned / matched | "
      "dead ms found (worst axis error, 2σ) | lag ms found (worst error %%, 2σ) | within, "
      "covered |\n|---|---|---|---|---|---|---|---|---|\n");
  for (double d : deads) {
    for (double l : lags) {
      const auto conf = run_one(options, "configured", d, l, std::nullopt, std::nullopt);
      const auto learn = run_one(options, "learned", d, l, std::nullopt, std::nullopt);
      const auto match = run_one(options, "configured", d, l, d, l);
      if (!conf || !learn || !match) return 2;
      const double ratio = learn->late_rms() / match->late_rms();
      const Check c = check(learn->result, d, l);
      double dead_mean = 0, lag_mean = 0;
      for (const control::TimingEstimate& e : learn->result.timing) {
        dead_mean += e.dead_time_s * 1e3 / 3.0;
        lag_mean += e.lag_s * 1e3 / 3.0;
      }
      all = all && ratio <= 1.3 && c.within && c.covered;
      std::printf(
          "| %.0f | %.0f | %.4f | %.4f | %.4f | %.2f %s | %.1f (%.1f, ±%.1f) | %.1f (%.0f %%, "
          "±%.1f) | %s, %s |\n",
          d, l, conf->late_rms(), learn->late_rms(), match->late_rms(), ratio,
          ratio <= 1.3 ? "" : "**> 1.3**", dead_mean, c.dead_err_ms, 2 * c.sigma_dead_ms, lag_mean,
          c.lag_err_pct, 2 * c.sigma_lag_ms, mark(c.within), mark(c.covered));
      std::fflush(stdout);
    }
  }
  // The drifting world: a motor warming up, cold dead time 25 ms and lag 40 ms towards 5 and
  // 15 ms with a 30 s time constant; each window against a world fixed at the drift's values at
  // the window's middle with gazed configured to them.
  const double cold_dead = 25, cold_lag = 40, warm_dead = 5, warm_lag = 15, warmup_s = 30;
  Options drift = options;
  drift.motor_warmup_s = warmup_s;
  drift.motor_warm_dead_time_ms = warm_dead;
  drift.motor_warm_lag_ms = warm_lag;
  const auto learn = run_one(drift, "learned", cold_dead, cold_lag, std::nullopt, std::nullopt);
  if (!learn) return 2;
  std::printf(
      "\nDrifting world (warm-up %.0f s: dead time %.0f -> %.0f ms, lag %.0f -> %.0f ms), "
      "learned against matched, rms per %.0f s window, °\n\n| window s | world dead ms | world "
      "lag ms | learned | matched | learned / matched |\n|---|---|---|---|---|---|\n",
      warmup_s, cold_dead, warm_dead, cold_lag, warm_lag, kWindowS);
  for (std::size_t w = 0; w < learn->n.size(); ++w) {
    const double mid = (static_cast<double>(w) + 0.5) * kWindowS;
    const double k = 1.0 - std::exp(-mid / warmup_s);
    const double d = cold_dead + (warm_dead - cold_dead) * k;
    const double l = cold_lag + (warm_lag - cold_lag) * k;
    const auto match = run_one(options, "configured", d, l, d, l);
    if (!match) return 2;
    const double ratio = learn->window_rms(w) / match->window_rms(w);
    const bool counted = static_cast<double>(w) * kWindowS >= kSettleS;
    if (counted) all = all && ratio <= 1.5;
    std::printf("| %.0f-%.0f | %.1f | %.1f | %.4f | %.4f | %.2f%s |\n",
                static_cast<double>(w) * kWindowS, (static_cast<double>(w) + 1) * kWindowS, d, l,
                learn->window_rms(w), match->window_rms(w), ratio,
                !counted ? " (learning)" : (ratio <= 1.5 ? "" : " **> 1.5**"));
    std::fflush(stdout);
  }
  std::printf("\n%s\n", all ? "every bound holds" : "a bound is not met (marked)");
  return all ? 0 : 1;
}

}  // namespace gazesim
