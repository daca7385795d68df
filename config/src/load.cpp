// The loader: walks the YAML tree against the parameter table, collects every error (unknown
// keys with a suggestion, duplicates, wrong types, bounds, cross-field rules), and only then
// decides. docs/config.md lists the rules.

#include "param_table.hpp"

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

namespace gazed::config {
namespace {

using detail::Decl;
using detail::Place;
using detail::Reporter;

std::string join(std::string_view prefix, std::string_view name) {
  return prefix.empty() ? std::string(name) : std::string(prefix) + "." + std::string(name);
}

// The shape the table implies: for every section path ("" is the root) its child names, in
// declaration order.
struct Shape {
  std::map<std::string, std::vector<std::string>, std::less<>> children;
  std::set<std::string, std::less<>> sections;

  Shape() {
    sections.insert("");
    for (const Decl& d : detail::declarations()) {
      std::string_view path = d.info.path;
      std::string prefix;
      for (std::size_t dot; (dot = path.find('.')) != std::string_view::npos;
           path.remove_prefix(dot + 1)) {
        add_child(prefix, std::string(path.substr(0, dot)));
        prefix = join(prefix, path.substr(0, dot));
        sections.insert(prefix);
      }
      add_child(prefix, std::string(path));
    }
  }
  void add_child(const std::string& prefix, const std::string& name) {
    auto& v = children[prefix];
    if (std::find(v.begin(), v.end(), name) == v.end()) v.push_back(name);
  }
};

const Shape& shape() {
  static const Shape s;
  return s;
}

// "stabilization.windw: unknown key (did you mean stabilization.window?)"
std::string unknown_key_message(std::string_view prefix, std::string_view name) {
  const Shape& s = shape();
  static const std::vector<std::string> kNone;
  const auto it = s.children.find(prefix);
  const std::vector<std::string>& known = it != s.children.end() ? it->second : kNone;
  if (detail::nearest(name, known))
    return detail::unknown_key(name, known, prefix.empty() ? "" : join(prefix, ""));
  // The same name in another section: "window" written under val.
  for (const Decl& d : detail::declarations()) {
    const std::string_view p = d.info.path;
    if (p.size() > name.size() && p.ends_with(name) && p[p.size() - name.size() - 1] == '.')
      return "unknown key (did you mean " + d.info.path + "?)";
  }
  std::string list;
  for (const std::string& c : known) list += (list.empty() ? "" : ", ") + c;
  return "unknown key; " +
         (prefix.empty() ? std::string("the sections are ") : join(prefix, "") + "* keys are ") +
         list;
}

// Where each key of the file was, and which values were refused.
struct Seen {
  std::unordered_map<std::string, YAML::Mark> marks;
  std::unordered_set<std::string> refused;
};

void walk(const YAML::Node& node, const std::string& prefix, const YAML::Mark& at, Config& config,
          Reporter& r, Seen& seen) {
  if (!node.IsDefined() || node.IsNull()) return;  // an empty section keeps its defaults
  if (!node.IsMap()) {
    std::string got = node.IsSequence() ? "a list" : "'" + node.Scalar() + "'";
    r.error(node.Mark().line >= 0 ? node.Mark() : at, prefix,
            prefix.empty() ? "expected a mapping of sections (val:, motors:, ...), got " + got
                           : "expected a mapping of " + prefix + ".* keys, got " + got);
    return;
  }
  detail::for_each_key(
      node, prefix, r,
      [&](const std::string& path, const Place& place) {
        seen.marks.emplace(path, place.key.Mark());
        if (const Decl* d = detail::find_declaration(path)) {
          if (!d->parse(place, config, r)) seen.refused.insert(path);
        } else if (shape().sections.contains(path)) {
          walk(place.value, path, place.key.Mark(), config, r, seen);
        } else {
          r.error(place.key.Mark(), path, unknown_key_message(prefix, place.key.Scalar()));
        }
      },
      [&](const std::string& path) { seen.refused.insert(path); });
}

// --- Rules between fields (docs/config.md "Rules between keys")

class Rules {
 public:
  Rules(const Config& c, const Seen& seen, Reporter& r) : c_(c), seen_(seen), r_(r) {}

  void run() {
    motor_lines();
    distinct_lines();
    in_flight();
    watchdog();
    filter_stability("stabilization.predictive.position", c_.stabilization.predictive.position);
    filter_stability("stabilization.predictive.rotation", c_.stabilization.predictive.rotation);
    if (c_.stabilization.predictive.maneuver.enabled) {
      filter_stability("stabilization.predictive.maneuver.position",
                       c_.stabilization.predictive.maneuver.position);
      filter_stability("stabilization.predictive.maneuver.rotation",
                       c_.stabilization.predictive.maneuver.rotation);
    }
    range_margin();
    arm();
  }

 private:
  // None of the keys was refused (a refused value keeps its default, which would mislead).
  bool usable(std::initializer_list<std::string_view> keys) const {
    return std::none_of(keys.begin(), keys.end(),
                        [&](std::string_view k) { return seen_.refused.contains(std::string(k)); });
  }
  void error(const std::string& key, std::string message) {
    const auto it = seen_.marks.find(key);
    if (it != seen_.marks.end())
      r_.error(it->second, key, std::move(message));
    else
      r_.error(key, std::move(message));
  }
  // The first of the keys the file gives (for the error's place), else the first key.
  std::string given(std::initializer_list<std::string> keys) const {
    for (const auto& k : keys) {
      if (seen_.marks.contains(k)) return k;
    }
    return *keys.begin();
  }

  void motor_lines() {
    if (!usable({"motors.device", "motors.tilt", "motors.left", "motors.right"})) return;
    const MotorsConfig& m = c_.motors;
    if (!m.device.empty() && m.per_axis()) {
      error(given({"motors.device"}),
            "give either motors.device (one controller for all three axes) or motors.tilt, "
            "motors.left and motors.right (one controller per axis), not both");
      return;
    }
    if (!m.per_axis()) return;
    std::vector<std::string> missing;
    if (m.tilt.empty()) missing.emplace_back("motors.tilt");
    if (m.left.empty()) missing.emplace_back("motors.left");
    if (m.right.empty()) missing.emplace_back("motors.right");
    if (missing.empty()) return;
    std::string list;
    for (std::size_t i = 0; i < missing.size(); ++i)
      list += (i == 0 ? "" : i + 1 == missing.size() ? " and " : ", ") + missing[i];
    error(given({"motors.tilt", "motors.left", "motors.right"}),
          list + (missing.size() == 1 ? " is" : " are") +
              " missing: one controller per axis needs all of motors.tilt, motors.left and "
              "motors.right");
  }

  void distinct_lines() {
    if (!usable({"val.device", "motors.device", "motors.tilt", "motors.left", "motors.right"}))
      return;
    const std::vector<std::pair<std::string, const std::string*>> lines{
        {"val.device", &c_.val.device},
        {"motors.device", &c_.motors.device},
        {"motors.tilt", &c_.motors.tilt},
        {"motors.left", &c_.motors.left},
        {"motors.right", &c_.motors.right}};
    for (std::size_t i = 0; i < lines.size(); ++i) {
      for (std::size_t j = 0; j < i; ++j) {
        if (!lines[i].second->empty() && *lines[i].second == *lines[j].second) {
          error(lines[i].first, detail::quote(*lines[i].second) + " is also " + lines[j].first +
                                    ": every controller needs a line of its own");
        }
      }
    }
  }

  void in_flight() {
    if (!usable({"motors.in_flight", "motors.buffer_size"})) return;
    if (c_.motors.in_flight > c_.motors.buffer_size) {
      error(given({"motors.in_flight", "motors.buffer_size"}),
            std::to_string(c_.motors.in_flight) + " is more than motors.buffer_size " +
                std::to_string(c_.motors.buffer_size) +
                ": the controller would overflow and stop every axis (PROTOCOLS.md)");
    }
  }

  // The watchdog must not trip between two regular samples: it waits at least two periods.
  void watchdog() {
    if (!usable({"watchdog.stream_timeout_ms", "val.protocol", "val.poll_hz", "val.baud",
                 "val.data_bits", "val.parity", "val.stop_bits"}))
      return;
    const ValConfig& v = c_.val;
    const double byte_ms = 1000.0 * v.bits_per_byte() / v.baud;
    // A VAL C line is about 40 bytes (PROTOCOLS.md); probocom adds the 2-byte request.
    double period_ms = kValFrameBytes * byte_ms;
    std::string why = "robotalk at " + std::to_string(v.baud) + " baud";
    if (v.protocol == Protocol::probocom) {
      period_ms = std::max(1000.0 / v.poll_hz, (kValFrameBytes + 2) * byte_ms);
      why = "probocom polled at " + number(v.poll_hz) + " Hz, " + std::to_string(v.baud) + " baud";
    }
    if (c_.watchdog.stream_timeout_ms < 2 * period_ms) {
      error(given({"watchdog.stream_timeout_ms", "val.poll_hz", "val.baud", "val.protocol"}),
            std::to_string(c_.watchdog.stream_timeout_ms) +
                " ms is shorter than two VAL sample periods (2 x " + number(period_ms) +
                " ms with " + why + "): the watchdog would stop the head between samples");
    }
  }

  // The g-h-k form of control/estimator.hpp (AbgGains) is stable iff 0 < alpha < 2,
  // 0 < beta < 4 - 2 alpha and 0 <= gamma < alpha beta / (2 - alpha) (Jury's test on the
  // characteristic polynomial of its error dynamics; gamma = 0 is the alpha-beta filter).
  void filter_stability(const std::string& s, const control::AbgGains& f) {
    const std::string a = s + ".alpha", b = s + ".beta", g = s + ".gamma";
    if (!usable({a, b, g})) return;
    if (!(f.beta < 4 - 2 * f.alpha)) {
      error(given({b, a}), "alpha " + number(f.alpha) + " and beta " + number(f.beta) +
                               " make the filter unstable: beta must be below 4 - 2 alpha = " +
                               number(4 - 2 * f.alpha));
      return;
    }
    const double gamma_max = f.alpha * f.beta / (2 - f.alpha);
    if (!(f.gamma < gamma_max)) {
      error(given({g, a, b}),
            "gamma " + number(f.gamma) +
                " makes the filter unstable: it must be below alpha beta / (2 - alpha) = " +
                number(gamma_max));
    }
  }

  // The stabilizer's ranges are motors.limits shrunk by the margin at both ends.
  void range_margin() {
    const std::string m = "stabilization.range_margin_deg";
    const double margin = c_.stabilization.range_margin_deg;
    const std::pair<std::string, const Interval<double>*> ranges[] = {
        {"motors.limits.tilt_deg", &c_.motors.limits.tilt_deg},
        {"motors.limits.pan_deg", &c_.motors.limits.pan_deg}};
    for (const auto& [key, range] : ranges) {
      if (!usable({m, key})) continue;
      if (!(range->max - range->min > 2 * margin)) {
        error(given({m, key}), number(margin) + " deg at both ends leaves nothing of " + key +
                                   " [" + number(range->min) + ", " + number(range->max) + "]");
      }
    }
  }

  // arm.dh is the custom model's table: required with it, refused with a named model (whose
  // table it would silently replace).
  void arm() {
    if (!usable({"arm.model", "arm.dh"})) return;
    const ArmConfig& a = c_.arm;
    if (a.model == ArmModel::custom && !a.dh) {
      error(given({"arm.model", "arm.dh"}),
            "arm.model custom needs arm.dh: 6 rows [d_mm, a_mm, alpha_deg, offset_deg, sign], one "
            "per joint");
    } else if (a.model != ArmModel::custom && a.dh) {
      error(given({"arm.dh", "arm.model"}),
            std::string("arm.dh is only read with arm.model custom; ") +
                std::string(to_string(a.model)) +
                " has its own table (set arm.model: custom to use this one)");
    }
  }

  static std::string number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", v);
    return buf;
  }

  static constexpr double kValFrameBytes = 40;

  const Config& c_;
  const Seen& seen_;
  Reporter& r_;
};

std::string folder_of(const std::string& path) {
  const auto slash = path.rfind('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

}  // namespace

std::string format(const Error& e) {
  std::string s = e.file;
  if (e.line > 0) s.append(":").append(std::to_string(e.line));
  s.append(": ");
  if (!e.key.empty()) s.append(e.key).append(": ");
  return s.append(e.message);
}

std::vector<std::string> LoadResult::messages() const {
  std::vector<std::string> m;
  for (const Error& e : errors) m.push_back(format(e));
  return m;
}

LoadResult parse_config(std::string_view yaml_text, std::string_view file_name,
                        std::string_view base_dir) {
  Reporter r{std::string(file_name), std::string(base_dir)};
  Config config = defaults();
  const std::optional<YAML::Node> root = detail::parse_yaml(yaml_text, r);
  if (!root) return LoadResult{std::nullopt, r.take_errors()};
  Seen seen;
  try {
    walk(*root, "", YAML::Mark::null_mark(), config, r, seen);
  } catch (const YAML::Exception& e) {  // yaml-cpp may still throw on odd trees; never escape
    r.error(e.mark, "", "YAML error: " + e.msg);
  }
  Rules(config, seen, r).run();
  std::vector<Error> errors = r.take_errors();
  std::stable_sort(errors.begin(), errors.end(), [](const Error& a, const Error& b) {
    const int la = a.line > 0 ? a.line : INT_MAX, lb = b.line > 0 ? b.line : INT_MAX;
    return la != lb ? la < lb : a.column < b.column;
  });
  if (!errors.empty()) return LoadResult{std::nullopt, std::move(errors)};
  return LoadResult{std::move(config), {}};
}

LoadResult load_config_file(const std::string& path) {
  Reporter r{path};
  const std::optional<std::string> text = detail::read_text_file(path, r);
  if (!text) return LoadResult{std::nullopt, r.take_errors()};
  return parse_config(*text, path, folder_of(path));
}

}  // namespace gazed::config
