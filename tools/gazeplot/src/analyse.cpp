// gazeplot --analyse: the numbers docs/figures.md states about a record, measured from it.

#include "gazed/plot/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>

namespace gazed::plot {

namespace {

/// `values` linearly interpolated at t (t within [ts.front(), ts.back()]).
double at(const std::vector<double>& ts, const std::vector<double>& values, double t) {
  const auto hi = std::upper_bound(ts.begin(), ts.end(), t);
  if (hi == ts.begin()) return values.front();
  if (hi == ts.end()) return values.back();
  const auto i = static_cast<std::size_t>(hi - ts.begin());
  const double s = (t - ts[i - 1]) / (ts[i] - ts[i - 1]);
  return values[i - 1] + s * (values[i] - values[i - 1]);
}

/// The record's rows where every one of `cols` has a finite value: their times and values.
struct Columns {
  std::vector<double> t;
  std::vector<std::vector<double>> v;
};
Columns columns(const Record& r, const std::vector<std::string>& cols) {
  Columns out;
  out.v.resize(cols.size());
  const auto tc = r.column("t_s");
  std::vector<std::size_t> idx;
  for (const auto& c : cols) {
    const auto i = r.column(c);
    if (!i || !tc) return out;
    idx.push_back(*i);
  }
  for (const auto& row : r.rows) {
    bool bad = false, ok = true;
    std::vector<double> vals;
    const auto t = number(row[*tc], bad);
    for (std::size_t i : idx) {
      const auto v = number(row[i], bad);
      ok = ok && v && std::isfinite(*v);
      vals.push_back(v ? *v : 0.0);
    }
    if (!ok || bad || !t || !std::isfinite(*t)) continue;
    if (!out.t.empty() && *t <= out.t.back()) continue;
    out.t.push_back(*t);
    for (std::size_t k = 0; k < vals.size(); ++k) out.v[k].push_back(vals[k]);
  }
  return out;
}

double rms(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return v.empty() ? 0.0 : std::sqrt(s / static_cast<double>(v.size()));
}

/// The share of consecutive rows at which the value changes (a step-like signal changes at
/// few; a smooth one at nearly every row).
double change_share(const std::vector<double>& v) {
  if (v.size() < 2) return 0;
  std::size_t n = 0;
  for (std::size_t i = 1; i < v.size(); ++i) n += v[i] != v[i - 1] ? 1 : 0;
  return static_cast<double>(n) / static_cast<double>(v.size() - 1);
}

__attribute__((format(printf, 2, 3))) void say(std::string& out, const char* fmt, ...) {
  char line[512];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(line, sizeof line, fmt, args);
  va_end(args);
  out += line;
}

}  // namespace

std::optional<Lead> lead_of(const std::vector<double>& t, const std::vector<double>& lead,
                            const std::vector<double>& ref, double max_lag_s) {
  if (t.size() < 8 || lead.size() != t.size() || ref.size() != t.size()) return std::nullopt;
  constexpr double dt = 0.001;
  const auto n = static_cast<std::size_t>((t.back() - t.front()) / dt);
  if (n < 8) return std::nullopt;
  std::vector<double> a(n), b(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double ti = t.front() + static_cast<double>(i) * dt;
    a[i] = at(t, lead, ti);
    b[i] = at(t, ref, ti);
  }
  const auto max_lag = static_cast<long>(std::min(max_lag_s / dt, static_cast<double>(n) / 4));
  // Pearson correlation of a(i) with b(i + lag) over the overlap.
  const auto corr = [&](long lag) {
    const std::size_t i0 = lag < 0 ? static_cast<std::size_t>(-lag) : 0;
    const std::size_t i1 = lag > 0 ? n - static_cast<std::size_t>(lag) : n;
    double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
    for (std::size_t i = i0; i < i1; ++i) {
      const double x = a[i], y = b[static_cast<std::size_t>(static_cast<long>(i) + lag)];
      sa += x, sb += y, saa += x * x, sbb += y * y, sab += x * y;
    }
    const double m = static_cast<double>(i1 - i0);
    const double cov = sab / m - sa / m * sb / m;
    const double va = saa / m - sa / m * sa / m, vb = sbb / m - sb / m * sb / m;
    return va > 0 && vb > 0 ? cov / std::sqrt(va * vb) : 0.0;
  };
  std::vector<double> c(static_cast<std::size_t>(2 * max_lag + 1));
  for (long lag = -max_lag; lag <= max_lag; ++lag)
    c[static_cast<std::size_t>(lag + max_lag)] = corr(lag);
  const auto best = static_cast<long>(std::max_element(c.begin(), c.end()) - c.begin());
  double refined = static_cast<double>(best - max_lag);
  if (best > 0 && best + 1 < static_cast<long>(c.size())) {
    const double l = c[static_cast<std::size_t>(best - 1)], m = c[static_cast<std::size_t>(best)],
                 r = c[static_cast<std::size_t>(best + 1)];
    const double den = l - 2 * m + r;
    if (den < 0) refined += 0.5 * (l - r) / den;
  }
  return Lead{refined * dt, c[static_cast<std::size_t>(best)]};
}

std::string analyse(const Record& r) {
  std::string out;
  const auto row = r.column("row");
  std::size_t samples = 0;
  for (const auto& x : r.rows) samples += row && x[*row] == "sample" ? 1 : 0;
  const Columns time = columns(r, {"t_pose_s"});
  const double span = time.t.size() > 1 ? time.t.back() - time.t.front() : 0.0;
  say(out,
      "record %s: method %s, %zu rows (%zu VAL frames), %.3f s of samples, mean interval %.2f ms\n",
      r.path.c_str(), r.method().c_str(), r.rows.size(), samples, span,
      time.t.size() > 1 ? 1e3 * span / static_cast<double>(time.t.size() - 1) : 0.0);
  for (const std::string axis : {"tilt", "left", "right"}) {
    const Columns c = columns(r, {"rate_" + axis + "_dps", "pid_" + axis + "_dps",
                                  "cmd_" + axis + "_dps", "sent_" + axis});
    if (c.t.size() < 8) continue;
    double sent = 0;
    for (double s : c.v[3]) sent += s;
    say(out,
        "%s: %zu stepped rows, sent at %.1f%%; the value changes from row to row at %.1f%% "
        "(rate before the PID), %.1f%% (PID output), %.1f%% (command)\n",
        axis.c_str(), c.t.size(), 100.0 * sent / static_cast<double>(c.t.size()),
        100.0 * change_share(c.v[0]), 100.0 * change_share(c.v[1]), 100.0 * change_share(c.v[2]));
    if (const auto l = lead_of(c.t, c.v[1], c.v[0]))
      say(out,
          "%s: the PID output leads the rate before the PID by %.1f ms (correlation %.4f); "
          "rms %.4f against %.4f deg/s\n",
          axis.c_str(), 1e3 * l->lead_s, l->correlation, rms(c.v[1]), rms(c.v[0]));
    const Columns a = columns(r, {"cmd_" + axis + "_dps", "aim_rate_" + axis + "_dps"});
    if (const auto l = lead_of(a.t, a.v[0], a.v[1]))
      say(out, "%s: the command leads the aim's rate by %.1f ms (correlation %.4f)\n", axis.c_str(),
          1e3 * l->lead_s, l->correlation);
  }
  for (const std::string view : {"", "true_"}) {
    const Columns g = columns(r, {view + "gaze_left_deg", view + "gaze_right_deg"});
    if (g.t.empty()) continue;
    say(out, "gaze error (%s): rms left %.4f deg, right %.4f deg over %zu rows\n",
        view.empty() ? "host's view" : "true", rms(g.v[0]), rms(g.v[1]), g.t.size());
  }
  return out;
}

}  // namespace gazed::plot
