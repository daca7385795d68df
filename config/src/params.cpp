// The parameter table: every key of gazed.yaml declared once, with its type,
// default, bounds or allowed values, unit, description, reloadability and the
// Config field it sets. docs/config.md explains each choice; its table is
// markdown_table() of this one.

#include "param_table.hpp"

#include "gazed/kinematics/head_geometry.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <optional>
#include <type_traits>
#include <utility>

namespace gazed::config::detail {
namespace {

// What a reload of a field retunes (params.hpp); kRestart: it needs a restart
// (a line, a link or the process).
constexpr Retunes kRestart = kRestartOnly;
constexpr Retunes kStabilizer = kRetuneStabilizer;

// ---------------------------------------------------------------------------------------------
// Reading scalars

std::string describe(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Undefined:
    case YAML::NodeType::Null: return "nothing";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
    case YAML::NodeType::Scalar: break;
  }
  if (n.Tag() == "!") return "the quoted string " + quote(n.Scalar());
  return "'" + n.Scalar() + "'";
}

// A plain (unquoted) scalar, or one explicitly tagged with one of `tags` (e.g.
// !!int).
bool is_plain_or_tagged(const YAML::Node& n, std::initializer_list<std::string_view> tags) {
  if (!n.IsScalar()) return false;
  if (n.Tag() == "?") return true;
  return std::find(tags.begin(), tags.end(), n.Tag()) != tags.end();
}

// Shortest text that reads back to the same double; whole numbers without an
// exponent.
std::string number_text(double v) {
  if (std::abs(v) < 1e15 && v == std::trunc(v)) return std::to_string(static_cast<std::int64_t>(v));
  std::array<char, 32> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), res.ptr);
}
std::string number_text(std::int64_t v) { return std::to_string(v); }
std::string number_text(int v) { return std::to_string(v); }

bool is_non_finite_spelling(std::string_view s) {
  std::string lower;
  for (char ch : s)
    lower.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(ch))));
  if (!lower.empty() && (lower.front() == '+' || lower.front() == '-')) lower.erase(0, 1);
  return lower == ".inf" || lower == ".nan" || lower == "inf" || lower == "nan" ||
         lower == "infinity";
}

// Reads a number of type T (an integer type or double) from a node; reports and
// returns nullopt when the node is not one. `key` and `what` ("" or "y: ")
// label the message.
template <class T>
std::optional<T> read_number(const YAML::Node& n, const YAML::Mark& mark, Reporter& r,
                             const std::string& key, const std::string& what) {
  constexpr bool integral = std::is_integral_v<T>;
  const char* expected = integral ? "an integer" : "a number";
  if (!is_plain_or_tagged(n, {"tag:yaml.org,2002:int", "tag:yaml.org,2002:float"})) {
    r.error(mark, key, what + "expected " + expected + ", got " + describe(n));
    return std::nullopt;
  }
  std::string_view s = n.Scalar();
  if (s.size() > 1 && s.front() == '+' && s[1] != '-' && s[1] != '+') s.remove_prefix(1);
  if constexpr (integral) {
    std::int64_t v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec == std::errc::result_out_of_range) {
      r.error(mark, key, what + "'" + n.Scalar() + "' is too large for an integer");
      return std::nullopt;
    }
    if (ec != std::errc{} || end != s.data() + s.size()) {
      r.error(mark, key, what + "expected an integer, got " + describe(n));
      return std::nullopt;
    }
    return static_cast<T>(v);
  } else {
    if (is_non_finite_spelling(s)) {
      r.error(mark, key, what + "'" + n.Scalar() + "' is not a finite number");
      return std::nullopt;
    }
    double v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec == std::errc::result_out_of_range || (ec == std::errc{} && !std::isfinite(v))) {
      r.error(mark, key, what + "'" + n.Scalar() + "' is not a finite number");
      return std::nullopt;
    }
    if (ec != std::errc{} || end != s.data() + s.size()) {
      r.error(mark, key, what + "expected a number, got " + describe(n));
      return std::nullopt;
    }
    return v;
  }
}

/// Inclusive bounds [min, max]; with min_exclusive, (min, max].
template <class T>
struct Bounds {
  T min;
  T max;
  bool min_exclusive = false;
  bool max_exclusive = false;
};

template <class T>
std::string bounds_text(const Bounds<T>& b) {
  return (b.min_exclusive ? "(" : "[") + number_text(b.min) + ", " + number_text(b.max) +
         (b.max_exclusive ? ")" : "]");
}

template <class T>
bool check_bounds(T v, const Bounds<T>& b, const YAML::Mark& mark, Reporter& r,
                  const std::string& key, const std::string& what) {
  if (b.min_exclusive ? !(v > b.min) : v < b.min) {
    r.error(mark, key,
            what + number_text(v) +
                (b.min_exclusive ? " must be greater than " : " is below the minimum ") +
                number_text(b.min));
    return false;
  }
  if (b.max_exclusive ? !(v < b.max) : v > b.max) {
    r.error(mark, key,
            what + number_text(v) +
                (b.max_exclusive ? " must be less than " : " is above the maximum ") +
                number_text(b.max));
    return false;
  }
  return true;
}

std::string count_text(std::size_t n) {
  return std::to_string(n) + (n == 1 ? " number" : " numbers");
}

// A string value: any scalar; an empty value reads as "".
std::optional<std::string> read_string(const Place& p, Reporter& r, const std::string& key,
                                       const std::string& expected) {
  if (!p.value.IsDefined() || p.value.IsNull()) return std::string();
  if (!p.value.IsScalar()) {
    r.error(p.mark(), key, "expected " + expected + ", got " + describe(p.value));
    return std::nullopt;
  }
  return p.value.Scalar();
}

// "'x' is not one of a, b, c (did you mean 'b'?)"
std::string not_one_of(const std::string& value, const std::vector<std::string>& names) {
  std::string msg = quote(value) + " is not one of ";
  std::string best;
  std::size_t best_d = std::string::npos;
  for (std::size_t i = 0; i < names.size(); ++i) {
    msg += (i ? ", " : "") + names[i];
    const std::size_t d = edit_distance(value, names[i]);
    if (d < best_d) {
      best_d = d;
      best = names[i];
    }
  }
  if (best_d <= std::max<std::size_t>(2, value.size() / 3)) msg += " (did you mean " + best + "?)";
  return msg;
}

template <std::size_t N>
std::string shape_text(const std::array<const char*, N>& names) {
  std::string s = "[";
  for (std::size_t i = 0; i < N; ++i) s += (i ? ", " : "") + std::string(names[i]);
  return s + "]";
}

template <class T, std::size_t N>
std::string list_text(const std::array<T, N>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < N; ++i) s += (i ? ", " : "") + number_text(v[i]);
  return s + "]";
}

// A flow list of exactly N numbers of type T: a wrong shape is "expected
// <expected>, got ..."; each element is read wide (int64 or double, so nothing
// wraps), checked against its bounds and reported at its own column, then
// narrowed.
template <class T, std::size_t N>
std::optional<std::array<T, N>> read_list(const Place& p, Reporter& r, const std::string& key,
                                          const std::string& expected,
                                          const std::array<const char*, N>& names,
                                          const std::array<Bounds<double>, N>& bounds) {
  if (!p.value.IsSequence() || p.value.size() != N) {
    r.error(p.mark(), key,
            "expected " + expected + ", got " +
                (p.value.IsSequence() ? count_text(p.value.size()) : describe(p.value)));
    return std::nullopt;
  }
  using Wide = std::conditional_t<std::is_integral_v<T>, std::int64_t, double>;
  std::array<T, N> v{};
  bool ok = true;
  for (std::size_t i = 0; i < N; ++i) {
    const YAML::Node e = p.value[i];
    const std::string what = std::string(names[i]) + ": ";
    const Bounds<Wide> b{static_cast<Wide>(bounds[i].min), static_cast<Wide>(bounds[i].max),
                         bounds[i].min_exclusive, bounds[i].max_exclusive};
    const auto x = read_number<Wide>(e, e.Mark(), r, key, what);
    if (x && check_bounds(*x, b, e.Mark(), r, key, what)) {
      v[i] = static_cast<T>(*x);
    } else {
      ok = false;
    }
  }
  if (!ok) return std::nullopt;
  return v;
}

template <std::size_t N>
std::array<Bounds<double>, N> same_bounds(const Bounds<double>& b) {
  std::array<Bounds<double>, N> a;
  a.fill(b);
  return a;
}

// ---------------------------------------------------------------------------------------------
// Builders, one per kind of value. `at` is a generic lambda giving the field of
// a Config.

template <class Access>
using FieldOf = std::remove_cvref_t<decltype(std::declval<Access>()(std::declval<Config&>()))>;

Decl info(std::string path, std::string type, std::string allowed, std::string unit,
          Retunes reloadable, std::string description) {
  Decl d;
  d.info = ParamInfo{std::move(path),
                     std::move(type),
                     {},
                     std::move(allowed),
                     std::move(unit),
                     std::move(description),
                     reloadable != kRestartOnly,
                     reloadable};
  return d;
}

template <class Access>
Decl integer(std::string path, std::int64_t def, Bounds<std::int64_t> b, std::string unit,
             Retunes reloadable, std::string description, Access at) {
  using T = FieldOf<Access>;
  Decl d =
      info(path, "integer", bounds_text(b), std::move(unit), reloadable, std::move(description));
  d.set_default = [at, def](Config& c) { at(c) = static_cast<T>(def); };
  d.parse = [at, b, path](const Place& p, Config& c, Reporter& r) {
    const auto v = read_number<std::int64_t>(p.value, p.mark(), r, path, "");
    if (!v || !check_bounds(*v, b, p.mark(), r, path, "")) return false;
    at(c) = static_cast<T>(*v);
    return true;
  };
  d.format = [at](const Config& c) { return number_text(static_cast<std::int64_t>(at(c))); };
  return d;
}

// An integer from a fixed set (baud rates, data bits, stop bits).
template <class Access>
Decl integer_of(std::string path, int def, std::vector<int> allowed, std::string unit,
                Retunes reloadable, std::string description, Access at) {
  std::string text;
  for (std::size_t i = 0; i < allowed.size(); ++i)
    text += (i ? ", " : "") + std::to_string(allowed[i]);
  Decl d = info(path, "integer", text, std::move(unit), reloadable, std::move(description));
  d.set_default = [at, def](Config& c) { at(c) = def; };
  d.parse = [at, allowed, text, path](const Place& p, Config& c, Reporter& r) {
    const auto v = read_number<std::int64_t>(p.value, p.mark(), r, path, "");
    if (!v) return false;
    if (std::find(allowed.begin(), allowed.end(), *v) == allowed.end()) {
      r.error(p.mark(), path, std::to_string(*v) + " is not one of " + text);
      return false;
    }
    at(c) = static_cast<int>(*v);
    return true;
  };
  d.format = [at](const Config& c) { return std::to_string(at(c)); };
  return d;
}

template <class Access>
Decl real(std::string path, double def, Bounds<double> b, std::string unit, Retunes reloadable,
          std::string description, Access at) {
  Decl d =
      info(path, "number", bounds_text(b), std::move(unit), reloadable, std::move(description));
  d.set_default = [at, def](Config& c) { at(c) = def; };
  d.parse = [at, b, path](const Place& p, Config& c, Reporter& r) {
    const auto v = read_number<double>(p.value, p.mark(), r, path, "");
    if (!v || !check_bounds(*v, b, p.mark(), r, path, "")) return false;
    at(c) = *v;
    return true;
  };
  d.format = [at](const Config& c) { return number_text(at(c)); };
  return d;
}

template <class Access>
Decl boolean(std::string path, bool def, Retunes reloadable, std::string description, Access at) {
  Decl d = info(path, "boolean", "true, false", "", reloadable, std::move(description));
  d.set_default = [at, def](Config& c) { at(c) = def; };
  d.parse = [at, path](const Place& p, Config& c, Reporter& r) {
    const std::string s = p.value.IsScalar() && p.value.Tag() != "!" ? p.value.Scalar() : "";
    if (s == "true" || s == "True" || s == "TRUE") {
      at(c) = true;
      return true;
    }
    if (s == "false" || s == "False" || s == "FALSE") {
      at(c) = false;
      return true;
    }
    r.error(p.mark(), path, "expected true or false, got " + describe(p.value));
    return false;
  };
  d.format = [at](const Config& c) { return std::string(at(c) ? "true" : "false"); };
  return d;
}

template <class E, std::size_t N, class Access>
Decl choice(std::string path, E def, std::array<E, N> all, Retunes reloadable,
            std::string description, Access at) {
  std::vector<std::string> names;
  for (E e : all) names.emplace_back(to_string(e));
  std::string text;
  for (std::size_t i = 0; i < names.size(); ++i) text += (i ? ", " : "") + names[i];
  Decl d = info(path, "choice", text, "", reloadable, std::move(description));
  d.set_default = [at, def](Config& c) { at(c) = def; };
  d.parse = [at, all, names, path](const Place& p, Config& c, Reporter& r) {
    if (!p.value.IsScalar()) {
      r.error(p.mark(), path,
              "expected one of " + names.front() + ", ..., got " + describe(p.value));
      return false;
    }
    for (std::size_t i = 0; i < N; ++i) {
      if (p.value.Scalar() == names[i]) {
        at(c) = all[i];
        return true;
      }
    }
    r.error(p.mark(), path, not_one_of(p.value.Scalar(), names));
    return false;
  };
  d.format = [at](const Config& c) { return std::string(to_string(at(c))); };
  return d;
}

struct PathRules {
  bool allow_empty;
  std::size_t max_bytes = 4095;  // PATH_MAX - 1
  const char* empty_means = "";  // for the docs: what an empty value does
};

template <class Access>
Decl path_value(std::string path, std::string def, PathRules rules, Retunes reloadable,
                std::string description, Access at) {
  std::string allowed = rules.allow_empty
                            ? std::string("empty (") + rules.empty_means + ") or a path"
                            : std::string("a path");
  if (rules.max_bytes < 4095) allowed += ", at most " + std::to_string(rules.max_bytes) + " bytes";
  Decl d = info(path, "path", allowed, "", reloadable, std::move(description));
  d.set_default = [at, def](Config& c) { at(c) = def; };
  d.parse = [at, rules, path](const Place& p, Config& c, Reporter& r) {
    const auto s = read_string(p, r, path, "a path");
    if (!s) return false;
    if (s->empty()) {
      if (rules.allow_empty) {
        at(c) = std::string();
        return true;
      }
      r.error(p.mark(), path, "must not be empty");
      return false;
    }
    std::string full = join_path(r.base_dir(), *s);
    if (full.size() > rules.max_bytes) {
      r.error(p.mark(), path,
              quote(full) + " is " + std::to_string(full.size()) + " bytes long, more than the " +
                  std::to_string(rules.max_bytes) + " it may have");
      return false;
    }
    at(c) = std::move(full);
    return true;
  };
  d.format = [at](const Config& c) { return quote(at(c)); };
  return d;
}

// A fixed-length list of numbers, e.g. [x, y, z].
template <std::size_t N, class Access>
Decl real_list(std::string path, std::array<double, N> def, std::array<const char*, N> names,
               Bounds<double> b, std::string unit, Retunes reloadable, std::string description,
               Access at) {
  const std::string shape = shape_text(names);
  Decl d = info(path, "list " + shape, "each in " + bounds_text(b), std::move(unit), reloadable,
                std::move(description));
  d.set_default = [at, def](Config& c) { at(c) = def; };
  d.parse = [at, b, names, shape, path](const Place& p, Config& c, Reporter& r) {
    const auto v = read_list<double, N>(p, r, path, std::to_string(N) + " numbers " + shape, names,
                                        same_bounds<N>(b));
    if (v) at(c) = *v;
    return v.has_value();
  };
  d.format = [at](const Config& c) { return list_text(at(c)); };
  return d;
}

// [low, high] with low < high (strict) or low <= high.
template <class Access>
Decl interval(std::string path, Interval<double> def, Bounds<double> b, bool strict,
              std::array<const char*, 2> names, std::string unit, Retunes reloadable,
              std::string description, Access at) {
  using T = decltype(FieldOf<Access>::min);
  const std::string shape = shape_text(names);
  const std::string type =
      std::string(std::is_integral_v<T> ? "integer" : "number") + " pair " + shape;
  Decl d =
      info(path, type,
           "each in " + bounds_text(b) + ", " + names[0] + (strict ? " < " : " <= ") + names[1],
           std::move(unit), reloadable, std::move(description));
  d.set_default = [at, def](Config& c) {
    at(c) = FieldOf<Access>{static_cast<T>(def.min), static_cast<T>(def.max)};
  };
  d.parse = [at, b, strict, names, shape, path](const Place& p, Config& c, Reporter& r) {
    const auto read = read_list<T, 2>(p, r, path, "2 numbers " + shape, names, same_bounds<2>(b));
    if (!read) return false;
    const std::array<T, 2>& v = *read;
    if (strict ? !(v[0] < v[1]) : v[0] > v[1]) {
      r.error(p.mark(), path,
              std::string(names[0]) + " " + number_text(v[0]) + " must be " +
                  (strict ? "below " : "at most ") + names[1] + " " + number_text(v[1]));
      return false;
    }
    at(c) = FieldOf<Access>{v[0], v[1]};
    return true;
  };
  d.format = [at](const Config& c) {
    return "[" + number_text(at(c).min) + ", " + number_text(at(c).max) + "]";
  };
  return d;
}

// File permission bits written in octal: 0660 (or 0o660, or quoted "0660").
template <class Access>
Decl octal_mode(std::string path, int def, Retunes reloadable, std::string description, Access at) {
  Decl d = info(path, "octal mode", "0000 .. 0777, with a leading 0", "", reloadable,
                std::move(description));
  d.set_default = [at, def](Config& c) { at(c) = def; };
  d.parse = [at, path](const Place& p, Config& c, Reporter& r) {
    std::string_view s =
        p.value.IsScalar() ? std::string_view(p.value.Scalar()) : std::string_view();
    const bool prefixed = s.starts_with("0o") || s.starts_with("0");
    if (s.starts_with("0o")) s.remove_prefix(2);
    int v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v, 8);
    if (!p.value.IsScalar() || !prefixed || s.empty() || ec != std::errc{} ||
        end != s.data() + s.size()) {
      r.error(p.mark(), path,
              "expected an octal mode with a leading 0 (e.g. 0660), got " + describe(p.value));
      return false;
    }
    if (v > 0777) {
      r.error(p.mark(), path, p.value.Scalar() + " is above the maximum 0777");
      return false;
    }
    at(c) = v;
    return true;
  };
  d.format = [at](const Config& c) {
    std::array<char, 8> buf{};
    const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), at(c), 8);
    std::string digits(buf.data(), res.ptr);
    return std::string(4 - std::min<std::size_t>(4, digits.size()), '0') + digits;
  };
  return d;
}

// head.profile: a built-in name, or a path (contains '/' or ends in .yaml /
// .yml).
Decl head_profile(std::string path, std::string def, Retunes reloadable, std::string description) {
  std::vector<std::string> names = kin::head_profile_names();
  std::string text;
  for (const auto& n : names) text += n + ", ";
  Decl d =
      info(path, "profile", text + "or a head file path", "", reloadable, std::move(description));
  d.set_default = [def](Config& c) { c.head.profile = def; };
  d.parse = [names, path](const Place& p, Config& c, Reporter& r) {
    const auto s = read_string(p, r, path, "a profile name or a path");
    if (!s) return false;
    if (s->empty()) {
      r.error(p.mark(), path, "must not be empty");
      return false;
    }
    if (is_head_file_path(*s)) {
      c.head.profile = join_path(r.base_dir(), *s);
      return true;
    }
    if (std::find(names.begin(), names.end(), *s) != names.end()) {
      c.head.profile = *s;
      return true;
    }
    r.error(p.mark(), path,
            not_one_of(*s, names) + "; a head file path contains '/' or ends in .yaml");
    return false;
  };
  d.format = [](const Config& c) {
    return is_head_file_path(c.head.profile) ? quote(c.head.profile) : c.head.profile;
  };
  return d;
}

// head.tool: nulltool | flange_tool | [X, Y, Z, O, A, T] (mm, deg; TR394 2.1,
// ERRATA conventions).
Decl head_tool(std::string path, Retunes reloadable, std::string description) {
  Decl d = info(path, "tool",
                "nulltool, flange_tool, or [X, Y, Z, O, A, T] with |X|,|Y|,|Z| "
                "<= 3000, O, A, T in [-360, 360]",
                "mm, deg", reloadable, std::move(description));
  d.set_default = [](Config& c) {
    c.head.tool_kind = ToolKind::nulltool;
    c.head.tool_val = kNulltoolVal;
  };
  d.parse = [path](const Place& p, Config& c, Reporter& r) {
    if (p.value.IsScalar()) {
      const std::vector<std::string> names{"nulltool", "flange_tool"};
      if (p.value.Scalar() == names[0]) {
        c.head.tool_kind = ToolKind::nulltool;
        c.head.tool_val = kNulltoolVal;
        return true;
      }
      if (p.value.Scalar() == names[1]) {
        c.head.tool_kind = ToolKind::flange_tool;
        c.head.tool_val = kFlangeToolVal;
        return true;
      }
      r.error(p.mark(), path,
              not_one_of(p.value.Scalar(), names) + ", nor a list [X, Y, Z, O, A, T]");
      return false;
    }
    const Bounds<double> mm{-3000, 3000}, deg{-360, 360};  // PROTOCOLS.md's ranges of a location
    const auto v =
        read_list<double, 6>(p, r, path, "nulltool, flange_tool or 6 numbers [X, Y, Z, O, A, T]",
                             {"X", "Y", "Z", "O", "A", "T"}, {mm, mm, mm, deg, deg, deg});
    if (!v) return false;
    c.head.tool_kind = ToolKind::custom;
    c.head.tool_val = *v;
    return true;
  };
  d.format = [](const Config& c) {
    if (c.head.tool_kind != ToolKind::custom) return std::string(to_string(c.head.tool_kind));
    return list_text(c.head.tool_val);
  };
  return d;
}

// arm.dh: absent or ~ (the model's table), or 6 rows [d_mm, a_mm, alpha_deg,
// offset_deg, sign], each element checked and reported at its own place.
Decl arm_dh(std::string path, Retunes reloadable, std::string description) {
  Decl d = info(path, "DH table",
                "~ (the model's), or 6 rows [d_mm, a_mm, alpha_deg, "
                "offset_deg, sign]: |d|, |a| <= 5000, "
                "alpha, offset in [-360, 360], sign 1 or -1",
                "mm, deg", reloadable, std::move(description));
  d.set_default = [](Config& c) { c.arm.dh.reset(); };
  d.parse = [path](const Place& p, Config& c, Reporter& r) {
    if (!p.value.IsDefined() || p.value.IsNull()) {
      c.arm.dh.reset();
      return true;
    }
    const std::string rows = "6 rows [d_mm, a_mm, alpha_deg, offset_deg, sign], one per joint";
    if (!p.value.IsSequence() || p.value.size() != 6) {
      r.error(p.mark(), path,
              "expected " + rows + ", got " +
                  (p.value.IsSequence()
                       ? std::to_string(p.value.size()) + (p.value.size() == 1 ? " row" : " rows")
                       : describe(p.value)));
      return false;
    }
    constexpr std::array<const char*, 5> kNames{"d_mm", "a_mm", "alpha_deg", "offset_deg", "sign"};
    const Bounds<double> mm{-5000, 5000}, deg{-360, 360}, any{-1e300, 1e300};
    std::array<DhRow, 6> table{};
    bool ok = true;
    for (std::size_t j = 0; j < 6; ++j) {
      const Place row{p.key, p.value[j]};
      std::array<std::string, 5> labels;
      std::array<const char*, 5> names{};
      for (std::size_t k = 0; k < 5; ++k) {
        labels[k] = "joint " + std::to_string(j + 1) + " " + kNames[k];
        names[k] = labels[k].c_str();
      }
      const auto v = read_list<double, 5>(
          row, r, path,
          "5 numbers [d_mm, a_mm, alpha_deg, offset_deg, sign] for joint " + std::to_string(j + 1),
          names, {mm, mm, deg, deg, any});
      if (!v) {
        ok = false;
        continue;
      }
      if ((*v)[4] != 1.0 && (*v)[4] != -1.0) {
        r.error(row.value[4].Mark(), path,
                labels[4] + ": " + number_text((*v)[4]) + " must be 1 or -1");
        ok = false;
        continue;
      }
      table[j] = DhRow{(*v)[0], (*v)[1], (*v)[2], (*v)[3], (*v)[4]};
    }
    if (!ok) return false;
    c.arm.dh = table;
    return true;
  };
  d.format = [](const Config& c) {
    if (!c.arm.dh) return std::string("~");
    std::string s = "[";
    for (std::size_t j = 0; j < 6; ++j) {
      const DhRow& w = (*c.arm.dh)[j];
      s += (j ? ", " : "") +
           list_text(std::array<double, 5>{w.d_mm, w.a_mm, w.alpha_deg, w.offset_deg, w.sign});
    }
    return s + "]";
  };
  return d;
}

// arm.base, arm.t6: absent or ~ (the model's frame), or a relative location [X,
// Y, Z, O, A, T].
template <class Access>
Decl arm_frame(std::string path, Retunes reloadable, std::string description, Access at) {
  Decl d = info(path, "frame",
                "~ (the model's), or [X, Y, Z, O, A, T] with |X|,|Y|,|Z| <= "
                "10000, O, A, T in [-360, 360]",
                "mm, deg", reloadable, std::move(description));
  d.set_default = [at](Config& c) { at(c).reset(); };
  d.parse = [at, path](const Place& p, Config& c, Reporter& r) {
    if (!p.value.IsDefined() || p.value.IsNull()) {
      at(c).reset();
      return true;
    }
    const Bounds<double> mm{-10000, 10000}, deg{-360, 360};
    const auto v =
        read_list<double, 6>(p, r, path, "~ or 6 numbers [X, Y, Z, O, A, T]",
                             {"X", "Y", "Z", "O", "A", "T"}, {mm, mm, mm, deg, deg, deg});
    if (!v) return false;
    at(c) = *v;
    return true;
  };
  d.format = [at](const Config& c) { return at(c) ? list_text(*at(c)) : std::string("~"); };
  return d;
}

// ---------------------------------------------------------------------------------------------
// The table

// The termios rates (Linux <asm-generic/termbits.h>), as the serial lines
// accept them.
const std::vector<int> kBaudRates{
    50,     75,     110,     134,     150,     200,     300,     600,     1200,    1800,
    2400,   4800,   9600,    19200,   38400,   57600,   115200,  230400,  460800,  500000,
    576000, 921600, 1000000, 1152000, 1500000, 2000000, 2500000, 3000000, 3500000, 4000000};

constexpr std::array kProtocols{Protocol::robotalk, Protocol::probocom};
constexpr std::array kParities{Parity::none, Parity::even, Parity::odd};
constexpr std::array kFlowControls{FlowControl::none, FlowControl::rtscts, FlowControl::xonxoff};
constexpr std::array kModes{control::Method::predictive, control::Method::differencing,
                            control::Method::jacobian};
constexpr std::array kArmModels{ArmModel::rochester_lab, ArmModel::puma560, ArmModel::custom};
constexpr std::array kPidInputs{control::PidInput::desired_velocity,
                                control::PidInput::velocity_error};
constexpr std::array kLogLevels{LogLevel::trace, LogLevel::debug,    LogLevel::info, LogLevel::warn,
                                LogLevel::error, LogLevel::critical, LogLevel::off};
constexpr std::array kScenarios{Scenario::circle, Scenario::sweep_y, Scenario::sweep_o,
                                Scenario::step,   Scenario::random,  Scenario::moving_target};

// The RS-232 settings of one line (PROTOCOLS.md: 9600 8N1, no flow control).
// `section` gives the SerialSettings part of a Config.
template <class Section>
void add_serial(std::vector<Decl>& t, const std::string& s, const std::string& line,
                Section section) {
  t.push_back(integer_of(
      s + ".baud", 9600, kBaudRates, "bit/s", kRestart,
      line + " speed (PROTOCOLS.md: 9600)", [section](auto& c) -> auto& {
        return section(c).baud;
      }));
  t.push_back(integer_of(
      s + ".data_bits", 8, {5, 6, 7, 8}, "bits", kRestart,
      line + " data bits per character", [section](auto& c) -> auto& {
        return section(c).data_bits;
      }));
  t.push_back(choice(
      s + ".parity", Parity::none, kParities, kRestart,
      line + " parity", [section](auto& c) -> auto& { return section(c).parity; }));
  t.push_back(integer_of(
      s + ".stop_bits", 1, {1, 2}, "bits", kRestart,
      line + " stop bits", [section](auto& c) -> auto& { return section(c).stop_bits; }));
  t.push_back(choice(
      s + ".flow_control", FlowControl::none, kFlowControls, kRestart,
      line + " flow control (rtscts: hardware, xonxoff: software)", [section](auto& c) -> auto& {
        return section(c).flow_control;
      }));
  t.push_back(interval(
      s + ".reopen_backoff_ms", {100, 5000}, {10, 600000}, false, {"first", "longest"}, "ms",
      kRestart,
      "a vanished " + line + " is reopened after `first`, the delay doubling up to `longest`",
      [section](auto& c) -> auto& { return section(c).reopen_backoff_ms; }));
}

// The five gains of one TR394 5 PID.
template <class Gains>
void add_pid(std::vector<Decl>& t, const std::string& s, const std::string& axis,
             control::PidGains def, Gains gains) {
  t.push_back(real(
      s + ".kp", def.kp, {0, 100}, "", kStabilizer,
      axis + " proportional gain Kp (TR394 5)", [gains](auto& c) -> auto& { return gains(c).kp; }));
  t.push_back(real(
      s + ".ki", def.ki, {0, 100}, "", kStabilizer,
      axis + " integral gain Ki, on the decayed sum of errors (TR394 5)",
      [gains](auto& c) -> auto& { return gains(c).ki; }));
  t.push_back(real(
      s + ".kd", def.kd, {0, 100}, "s", kStabilizer,
      axis + " differential gain Kd, on (e_n - e_(n-1)) / dt (TR394 5)", [gains](auto& c) -> auto& {
        return gains(c).kd;
      }));
  t.push_back(real(
      s + ".c", def.c, {0, 1, false, true}, "", kStabilizer,
      axis + " integral decay c: the sum is sum_k c^(n-k) e_k (TR394 5)",
      [gains](auto& c) -> auto& { return gains(c).c; }));
  t.push_back(real(
      s + ".kg", def.kg, {0, 10}, "", kStabilizer,
      axis + " global gain Kg (TR394 5)", [gains](auto& c) -> auto& { return gains(c).kg; }));
}

// The three gains of one g-h-k filter (control/estimator.hpp AbgGains).
template <class Gains>
void add_filter(std::vector<Decl>& t, const std::string& s, const std::string& what,
                control::AbgGains def, Gains gains) {
  t.push_back(real(
      s + ".alpha", def.alpha, {0, 1, true}, "", kStabilizer,
      "predictive: " + what + " filter gain on the residual", [gains](auto& c) -> auto& {
        return gains(c).alpha;
      }));
  t.push_back(real(
      s + ".beta", def.beta, {0, 4, true, true}, "", kStabilizer,
      "predictive: " + what + " filter rate gain, on residual / dt", [gains](auto& c) -> auto& {
        return gains(c).beta;
      }));
  t.push_back(real(
      s + ".gamma", def.gamma, {0, 4, false, true}, "", kStabilizer,
      "predictive: " + what + " filter acceleration gain, on 2 residual / dt^2 (0: alpha-beta)",
      [gains](auto& c) -> auto& { return gains(c).gamma; }));
}

std::vector<Decl> build_table() {
  std::vector<Decl> t;
  const auto val = [](auto& c) -> auto& { return c.val; };
  const auto motors = [](auto& c) -> auto& { return c.motors; };

  // --- val: the VAL II line (TR394 4, PROTOCOLS.md robotalk / probocom)
  t.push_back(path_value(
      "val.device", "", {true, 4095, "the VAL side is simulated"}, kRestart,
      "the VAL II serial line", [](auto& c) -> auto& { return c.val.device; }));
  add_serial(t, "val", "VAL line", val);
  t.push_back(choice(
      "val.protocol", Protocol::robotalk, kProtocols, kRestart,
      "robotalk: VAL pushes C lines (0.1 unit); probocom: gazed polls with L "
      "(integers)",
      [](auto& c) -> auto& { return c.val.protocol; }));
  t.push_back(real(
      "val.poll_hz", 15, {1, 50}, "Hz", kRetunePoller,
      "probocom request rate (TR394 4: about 15 Hz); unused with robotalk",
      [](auto& c) -> auto& { return c.val.poll_hz; }));
  t.push_back(integer(
      "val.reply_timeout_ms", 250, {20, 10000}, "ms", kRestart,
      "probocom: a request unanswered this long is a timeout (PROTOCOLS.md: "
      "250)",
      [](auto& c) -> auto& { return c.val.reply_timeout_ms; }));

  // --- motors: the head's controller (PROTOCOLS.md "Motor controller")
  t.push_back(path_value(
      "motors.device", "", {true, 4095, "see motors.tilt/left/right"}, kRestart,
      "one controller line for all three axes", [](auto& c) -> auto& { return c.motors.device; }));
  t.push_back(path_value(
      "motors.tilt", "", {true, 4095, "no per-axis line"}, kRestart,
      "per-axis form: the tilt controller's line (with left and right, instead "
      "of device)",
      [](auto& c) -> auto& { return c.motors.tilt; }));
  t.push_back(path_value(
      "motors.left", "", {true, 4095, "no per-axis line"}, kRestart,
      "per-axis form: the left pan controller's line",
      [](auto& c) -> auto& { return c.motors.left; }));
  t.push_back(path_value(
      "motors.right", "", {true, 4095, "no per-axis line"}, kRestart,
      "per-axis form: the right pan controller's line",
      [](auto& c) -> auto& { return c.motors.right; }));
  add_serial(t, "motors", "motor line", motors);
  t.push_back(integer(
      "motors.buffer_size", 8, {1, 64}, "commands", kRestart,
      "the controller's input buffer; one more command overflows it "
      "(PROTOCOLS.md: 8)",
      [](auto& c) -> auto& { return c.motors.buffer_size; }));
  t.push_back(integer(
      "motors.in_flight", 2, {1, 64}, "commands", kRestart,
      "unanswered commands gazed allows itself per controller, at most "
      "buffer_size",
      [](auto& c) -> auto& { return c.motors.in_flight; }));
  t.push_back(real(
      "motors.readback_hz", 5, {0, 50}, "Hz", kRetuneMotorLinks | kRetuneSupervisor,
      "rate of P angle read-backs per axis; 0: none (angles dead-reckoned from "
      "commands)",
      [](auto& c) -> auto& { return c.motors.readback_hz; }));
  t.push_back(integer(
      "motors.reply_timeout_ms", 250, {20, 10000}, "ms", kRestart,
      "a command unanswered this long: the controller is queried and the "
      "window reset",
      [](auto& c) -> auto& { return c.motors.reply_timeout_ms; }));
  t.push_back(interval(
      "motors.limits.tilt_deg", {-40, 40}, {-90, 90}, true, {"min", "max"}, "deg",
      kStabilizer | kRetuneMotorLinks, "tilt range commanded (PROTOCOLS.md: ±40)",
      [](auto& c) -> auto& { return c.motors.limits.tilt_deg; }));
  t.push_back(interval(
      "motors.limits.pan_deg", {-60, 60}, {-180, 180}, true, {"min", "max"}, "deg",
      kStabilizer | kRetuneMotorLinks, "range of each pan commanded (PROTOCOLS.md: ±60)",
      [](auto& c) -> auto& { return c.motors.limits.pan_deg; }));
  t.push_back(real(
      "motors.limits.velocity_dps", 90, {0, 360, true}, "deg/s", kStabilizer | kRetuneMotorLinks,
      "|velocity| commanded to any axis (PROTOCOLS.md: 90)",
      [](auto& c) -> auto& { return c.motors.limits.velocity_dps; }));
  t.push_back(real(
      "motors.limits.acceleration_dps2", 1000, {0, 100000, true}, "deg/s^2", kStabilizer,
      "|change of commanded velocity| per second, any axis",
      [](auto& c) -> auto& { return c.motors.limits.acceleration_dps2; }));
  t.push_back(real(
      "motors.delay_ms", 20, {0, 500}, "ms", kStabilizer,
      "motor delay (TR394 8): the axes' first-order velocity-lag time constant "
      "that prediction compensates",
      [](auto& c) -> auto& { return c.motors.delay_ms; }));

  // --- head: geometry and TOOL
  t.push_back(head_profile("head.profile", "tr394", kRestart,
                           "head constants: a built-in set (ERRATA.md "
                           "\"Constant sets\") or a head file"));
  t.push_back(head_tool("head.tool", kRestart,
                        "the TOOL VAL is set to, relative to T6 (TR394 2.1; "
                        "VAL's TOOL command)"));

  // --- arm: forward kinematics of VAL precision points (TR259 13.3,
  // shared/reference/puma-dh.md)
  t.push_back(choice(
      "arm.model", ArmModel::rochester_lab, kArmModels, kRestart,
      "the Puma's DH table for P frames: rochester-lab (inferred from TR259 "
      "13.3), puma560 (Corke), custom (arm.dh)",
      [](auto& c) -> auto& { return c.arm.model; }));
  t.push_back(arm_dh("arm.dh", kRestart,
                     "arm.model custom: the table, theta_i = sign q_i + offset "
                     "(standard DH); required with custom, refused otherwise"));
  t.push_back(arm_frame(
      "arm.base", kRestart,
      "LAB from the DH base frame, as a relative location (zeros: identity); "
      "~: the model's (identity)",
      [](auto& c) -> auto& { return c.arm.base; }));
  t.push_back(arm_frame(
      "arm.t6", kRestart,
      "the DH end frame relative to T6, as a TOOL setting; ~: the model's "
      "(rochester-lab: NULLTOOL, else identity)",
      [](auto& c) -> auto& { return c.arm.t6; }));

  // --- stabilization (TR394 5-7)
  t.push_back(choice(
      "stabilization.mode", control::Method::predictive, kModes, kStabilizer,
      "predictive (default), differencing (TR394 5, eq. 6) or jacobian (TR394 "
      "6.1); switches bumplessly",
      [](auto& c) -> auto& { return c.stabilization.mode; }));
  t.push_back(real_list<3>(
      "stabilization.target_lab_mm", {2140, -170, 805}, {"x", "y", "z"}, {-100000, 100000}, "mm",
      kRetuneTarget, "the LAB point both cameras fix (default: TR394 7's target)",
      [](auto& c) -> auto& { return c.stabilization.target_lab_mm; }));
  t.push_back(real_list<3>(
      "stabilization.target_velocity_lab_mm_s", {0, 0, 0}, {"x", "y", "z"}, {-10000, 10000}, "mm/s",
      kRetuneTarget, "the target's LAB velocity (a moving target)",
      [](auto& c) -> auto& { return c.stabilization.target_velocity_lab_mm_s; }));
  t.push_back(integer(
      "stabilization.window", 10, {2, 255}, "samples", kStabilizer,
      "distance in samples between the two differenced locations (TR394 6.2: "
      "10; the history holds 256)",
      [](auto& c) -> auto& { return c.stabilization.window; }));
  t.push_back(integer(
      "stabilization.send_every", 4, {1, 100}, "samples", kStabilizer,
      "differencing/jacobian: a velocity command every n samples (TR394 6.2 "
      "\"threshold\": 4)",
      [](auto& c) -> auto& { return c.stabilization.send_every; }));
  t.push_back(choice(
      "stabilization.pid_input", control::PidInput::desired_velocity, kPidInputs, kStabilizer,
      "differencing/jacobian: the PID is fed the desired rate, or desired "
      "minus commanded rate",
      [](auto& c) -> auto& { return c.stabilization.pid_input; }));
  add_pid(
      t, "stabilization.pid.tilt", "tilt", {1.5, 0.1, 0.5, 0.46, 0.58},
      [](auto& c) -> auto& { return c.stabilization.pid.tilt; });
  add_pid(
      t, "stabilization.pid.pan", "pan", {1.0, 0.1, 0.5, 0.46, 0.58},
      [](auto& c) -> auto& { return c.stabilization.pid.pan; });
  t.push_back(real(
      "stabilization.bumpless_tau_ms", 200, {0, 10000}, "ms", kStabilizer,
      "after a mode switch the command moves to the new mode's with this time "
      "constant",
      [](auto& c) -> auto& { return c.stabilization.bumpless_tau_ms; }));
  t.push_back(real(
      "stabilization.restart_gap_ms", 500, {0, 60000, true}, "ms", kStabilizer | kRetuneSupervisor,
      "a gap this long between VAL samples restarts the history and the filter",
      [](auto& c) -> auto& { return c.stabilization.restart_gap_ms; }));
  t.push_back(real(
      "stabilization.range_margin_deg", 1, {0, 20}, "deg", kStabilizer,
      "the stabilizer slows to a stop this far inside motors.limits' angle "
      "ranges",
      [](auto& c) -> auto& { return c.stabilization.range_margin_deg; }));
  // The predictive method (control/tuning.hpp): g-h-k filters of
  // docs/config.md, defaults the fading-memory gains of theta = 0.6: 1 -
  // theta^3, 1.5 (1 - theta)^2 (1 + theta), (1 - theta)^3 / 2.
  add_filter(
      t, "stabilization.predictive.position", "position", {0.784, 0.384, 0.032},
      [](auto& c) -> auto& { return c.stabilization.predictive.position; });
  add_filter(
      t, "stabilization.predictive.rotation", "orientation", {0.784, 0.384, 0.032},
      [](auto& c) -> auto& { return c.stabilization.predictive.rotation; });
  t.push_back(real(
      "stabilization.predictive.feedback_gain_per_s", 10, {0, 1000}, "1/s", kStabilizer,
      "predictive: rate added per radian of angle error (aim at predicted pose "
      "- motor angle)",
      [](auto& c) -> auto& { return c.stabilization.predictive.feedback_gain_per_s; }));
  t.push_back(real(
      "stabilization.predictive.readback_gain", 1, {0, 1}, "", kStabilizer,
      "predictive: share of a read-back's disagreement with the dead-reckoned "
      "angle taken at once",
      [](auto& c) -> auto& { return c.stabilization.predictive.readback_gain; }));
  t.push_back(integer(
      "stabilization.predictive.send_every", 1, {1, 100}, "samples", kStabilizer,
      "predictive: a velocity command every n samples",
      [](auto& c) -> auto& { return c.stabilization.predictive.send_every; }));

  // --- watchdog
  t.push_back(integer(
      "watchdog.stream_timeout_ms", 250, {20, 60000}, "ms", kStabilizer | kRetuneSupervisor,
      "no VAL sample for this long: every axis is stopped until samples return",
      [](auto& c) -> auto& { return c.watchdog.stream_timeout_ms; }));

  // --- control socket
  t.push_back(path_value(
      "control.socket", "/run/gazed/gazed.sock", {false, 107}, kRestart,
      "the control socket gazectl talks to (a Unix socket path holds 107 "
      "bytes)",
      [](auto& c) -> auto& { return c.control.socket; }));
  t.push_back(octal_mode(
      "control.socket_mode", 0660, kRestart, "permission bits of the socket",
      [](auto& c) -> auto& { return c.control.socket_mode; }));
  t.push_back(integer(
      "control.max_line_bytes", 65536, {256, 16777216}, "bytes", kRestart,
      "longest request line; a longer one closes the connection",
      [](auto& c) -> auto& { return c.control.max_line_bytes; }));
  t.push_back(integer(
      "control.max_clients", 16, {1, 256}, "connections", kRestart,
      "simultaneous control connections; more are refused",
      [](auto& c) -> auto& { return c.control.max_clients; }));
  t.push_back(real(
      "control.max_watch_hz", 50, {0.1, 1000}, "Hz", kRestart,
      "highest rate a watch client may ask for; faster requests are capped",
      [](auto& c) -> auto& { return c.control.max_watch_hz; }));

  // --- record
  t.push_back(path_value(
      "record.path", "", {true, 4095, "no capture"}, kRestart,
      "gazecap file of every byte on the serial lines (PROTOCOLS.md "
      "\"Captures\")",
      [](auto& c) -> auto& { return c.record.path; }));

  // --- log
  t.push_back(choice(
      "log.level", LogLevel::info, kLogLevels, kRestart, "least severe level logged",
      [](auto& c) -> auto& { return c.log.level; }));
  t.push_back(real(
      "log.status_interval_s", 60, {0, 86400}, "s", kRestart,
      "a status line (rates, errors, counters) in the log this often; 0: never",
      [](auto& c) -> auto& { return c.log.status_interval_s; }));

  // --- calibration
  t.push_back(path_value(
      "calibration.path", "/var/lib/gazed/calibration.yaml", {true, 4095, "no offsets"}, kRestart,
      "motor zero offsets written by `gazectl zero`, applied at start",
      [](auto& c) -> auto& { return c.calibration.path; }));

  // --- realtime
  t.push_back(integer(
      "realtime.sched_fifo_priority", 0, {0, 99}, "", kRestart,
      "SCHED_FIFO priority of the control loop; 0: normal scheduling",
      [](auto& c) -> auto& { return c.realtime.sched_fifo_priority; }));
  t.push_back(boolean(
      "realtime.lock_memory", false, kRestart,
      "lock all memory (mlockall) so the loop never waits for a page",
      [](auto& c) -> auto& { return c.realtime.lock_memory; }));

  // --- simulator
  t.push_back(choice(
      "simulator.scenario", Scenario::circle, kScenarios, kRestart,
      "the simulated arm's motion when val.device is empty (circle: TR394 7)",
      [](auto& c) -> auto& { return c.simulator.scenario; }));
  t.push_back(integer(
      "simulator.seed", 1, {0, 2147483647}, "", kRestart,
      "seed of the simulator's noise; the same seed gives the same run",
      [](auto& c) -> auto& { return c.simulator.seed; }));
  t.push_back(real(
      "simulator.motor_lag_ms", 20, {0, 1000}, "ms", kRestart,
      "time constant of the simulated motors' first-order velocity lag",
      [](auto& c) -> auto& { return c.simulator.motor_lag_ms; }));

  // The defaults as YAML text, for the docs, from the bindings themselves.
  Config d{};
  for (const Decl& decl : t) decl.set_default(d);
  for (Decl& decl : t) decl.info.default_value = decl.format(d);
  return t;
}

}  // namespace

const std::vector<Decl>& declarations() {
  static const std::vector<Decl> table = build_table();
  return table;
}

}  // namespace gazed::config::detail
