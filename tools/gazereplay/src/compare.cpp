// What the replay sent against what the live daemon sent (docs/replay.md "Comparison").

#include "gazed/drivers/motor_codec.hpp"
#include "gazed/replay/replay.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

namespace gazed::replay {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
const char* const kAxisNames[3] = {"T", "L", "R"};

/// `v` printed "%.3f", or "%g" when `f` is "%g".
std::string fmt(const char* f, double v) {
  char b[64];
  if (f[1] == 'g')
    std::snprintf(b, sizeof b, "%g", v);
  else
    std::snprintf(b, sizeof b, "%.3f", v);
  return b;
}

/// One axis's commanded motion from a time on: a velocity, or a slew (to an angle).
struct State {
  double t_s = -kInf;
  bool slew = false;
  double v = 0;  ///< deg/s, or the slew's target
  std::string text() const { return slew ? "slew " + fmt("%.3f", v) : fmt("%.3f", v); }
};

/// |Δ velocity|; slews are equal (0) when their targets are within `angle_deg`, else apart (inf).
double distance(const State& a, const State& b, double angle_deg) {
  if (a.slew != b.slew) return kInf;
  return a.slew ? (std::abs(a.v - b.v) <= angle_deg ? 0.0 : kInf) : std::abs(a.v - b.v);
}

/// The step function of each axis; starts at 0 (both sides assume the same).
std::array<std::vector<State>, 3> motion(const std::vector<Command>& cmds, double until_s) {
  std::array<std::vector<State>, 3> f;
  for (auto& a : f) a.push_back(State{});
  for (const auto& c : cmds) {
    if (!drivers::is_motor_port(c.port) || c.t_s > until_s) continue;
    if (c.code == 'V' || c.code == 'A')
      f[static_cast<std::size_t>(c.axis)].push_back(State{c.t_s, c.code == 'A', c.value});
    else if (c.code == 'S')
      for (auto& a : f) a.push_back(State{c.t_s, false, 0});
  }
  return f;
}

/// The state of f at time t (the last change at or before it).
const State& at(const std::vector<State>& f, double t) {
  auto it =
      std::upper_bound(f.begin(), f.end(), t, [](double x, const State& s) { return x < s.t_s; });
  return *std::prev(it);
}

/// Closest state of g to `s` within [t - w, t + w]; returns the distance.
double closest(const std::vector<State>& g, double t, double w, const State& s, double angle_deg) {
  double best = distance(at(g, t - w), s, angle_deg);
  for (const auto& x : g)
    if (x.t_s > t - w && x.t_s <= t + w) best = std::min(best, distance(x, s, angle_deg));
  return best;
}

std::string key_of(const Command& c) {
  std::string k(1, c.code);
  if (c.axis >= 0) k += kAxisNames[c.axis];
  if (c.port == drivers::CapturePort::val) k = "val " + k;
  return k;
}

}  // namespace

std::vector<TimedChunk> tx_of(const drivers::Capture& capture) {
  std::vector<TimedChunk> out;
  for (const auto& r : capture.records)
    if (r.dir == drivers::CaptureDirection::tx) out.push_back(TimedChunk{r.t_s, r.port, r.bytes});
  return out;
}

std::vector<Command> commands_of(const std::vector<TimedChunk>& chunks) {
  std::vector<Command> out;
  std::string line[5];  // one per capture port (a line per axis splits on its own)
  for (const auto& ch : chunks) {
    const auto p = static_cast<std::size_t>(ch.port);
    for (const char b : ch.bytes) {
      if (b != '\r' && b != '\n') {
        line[p] += b;
        continue;
      }
      if (line[p].empty()) continue;
      Command c;
      c.t_s = ch.t_s;
      c.port = ch.port;
      c.text = line[p];
      line[p].clear();
      if (ch.port == drivers::CapturePort::val) {
        c.code = c.text == "L" || c.text == "J" ? c.text[0] : '?';
      } else {
        const auto m = drivers::parse_motor_command(c.text, drivers::AxisSet::all());
        if (!m.command) {
          c.code = 'E';
        } else {
          using K = drivers::MotorCommand::Kind;
          const auto& mc = *m.command;
          c.code = mc.kind == K::velocity   ? 'V'
                   : mc.kind == K::slew     ? 'A'
                   : mc.kind == K::position ? 'P'
                   : mc.kind == K::stop     ? 'S'
                                            : 'Q';
          if (mc.kind == K::velocity || mc.kind == K::slew || mc.kind == K::position)
            c.axis = static_cast<int>(drivers::axis_index(mc.axis));
          c.value = mc.value;
        }
      }
      out.push_back(std::move(c));
    }
  }
  return out;
}

Comparison compare(const std::vector<Command>& expected, const std::vector<Command>& got,
                   const Tolerances& tol, double until_s) {
  Comparison r;
  const double w = tol.time_ms / 1000.0;
  for (const auto& c : expected)
    if (c.t_s <= until_s) {
      ++r.expected_commands;
      r.expected_velocity += c.code == 'V';
    }
  for (const auto& c : got)
    if (c.t_s <= until_s) {
      ++r.got_commands;
      r.got_velocity += c.code == 'V';
    }

  // Velocities: every change on one side must be matched on the other within ±w.
  const auto fe = motion(expected, until_s), fg = motion(got, until_s);
  for (std::size_t a = 0; a < 3; ++a) {
    for (int side = 0; side < 2; ++side) {
      const auto& mine = side == 0 ? fe[a] : fg[a];
      const auto& other = side == 0 ? fg[a] : fe[a];
      double last_reported = -kInf;
      for (std::size_t i = 1; i < mine.size(); ++i) {
        const State& s = mine[i];
        const double d = closest(other, s.t_s, w, s, tol.angle_deg);
        if (std::isfinite(d)) r.max_velocity_diff_dps = std::max(r.max_velocity_diff_dps, d);
        const double limit = s.slew ? 0.0 : tol.velocity_dps;
        if (d <= limit || s.t_s - last_reported <= w) continue;
        last_reported = s.t_s;
        const State& o = at(other, s.t_s);
        Difference diff{s.t_s,
                        kAxisNames[a],
                        side == 0 ? s.text() : o.text(),
                        side == 0 ? o.text() : s.text(),
                        {}};
        diff.note = std::isfinite(d)
                        ? "differs by " + fmt("%.3f", d) + " °/s within ±" +
                              fmt("%g", tol.time_ms) + " ms (> " + fmt("%g", tol.velocity_dps) + ")"
                        : std::string(side == 0 ? "the replay never commands this"
                                                : "the capture never commands this") +
                              " within ±" + fmt("%g", tol.time_ms) + " ms";
        r.differences.push_back(std::move(diff));
      }
    }
  }

  // Everything but V, paired in order per kind and axis.
  std::map<std::string, std::pair<std::vector<const Command*>, std::vector<const Command*>>> kinds;
  for (const auto& c : expected)
    if (c.code != 'V' && c.t_s <= until_s) kinds[key_of(c)].first.push_back(&c);
  for (const auto& c : got)
    if (c.code != 'V' && c.t_s <= until_s) kinds[key_of(c)].second.push_back(&c);
  for (const auto& [key, lists] : kinds) {
    const auto& [e, g] = lists;
    std::size_t i = 0, j = 0;
    while (i < e.size() || j < g.size()) {
      if (i < e.size() && j < g.size() && std::abs(e[i]->t_s - g[j]->t_s) <= w) {
        r.max_time_diff_ms = std::max(r.max_time_diff_ms, 1000.0 * std::abs(e[i]->t_s - g[j]->t_s));
        if (e[i]->code == 'A' && std::abs(e[i]->value - g[j]->value) > tol.angle_deg)
          r.differences.push_back({e[i]->t_s, key, e[i]->text, g[j]->text,
                                   "slew targets differ by " +
                                       fmt("%.3f", std::abs(e[i]->value - g[j]->value)) + "° (> " +
                                       fmt("%g", tol.angle_deg) + ")"});
        else if (e[i]->code == 'E' && e[i]->text != g[j]->text)
          r.differences.push_back(
              {e[i]->t_s, key, e[i]->text, g[j]->text, "unparsable lines differ"});
        ++i, ++j;
      } else if (j >= g.size() || (i < e.size() && e[i]->t_s < g[j]->t_s)) {
        r.differences.push_back(
            {e[i]->t_s, key, e[i]->text, "-",
             "missing from the replay (none within ±" + fmt("%g", tol.time_ms) + " ms)"});
        ++i;
      } else {
        r.differences.push_back({g[j]->t_s, key, "-", g[j]->text,
                                 "extra in the replay (none in the capture within ±" +
                                     fmt("%g", tol.time_ms) + " ms)"});
        ++j;
      }
    }
  }
  std::stable_sort(r.differences.begin(), r.differences.end(),
                   [](const Difference& a, const Difference& b) { return a.t_s < b.t_s; });
  return r;
}

}  // namespace gazed::replay
