#pragma once
// Internal: the builders of the parameter table (params.cpp), one per kind of value. Each
// returns a Decl: the parameter's ParamInfo, and the three bindings to its Config field
// (set_default, parse, format). `at` is a generic lambda giving the field of a Config.

#include "param_table.hpp"
#include "yaml_read.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cstdint>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace gazed::config::detail {

template <class Access>
using FieldOf = std::remove_cvref_t<decltype(std::declval<Access>()(std::declval<Config&>()))>;

/// A Decl with its ParamInfo filled in (default_value comes later, from the bindings).
Decl info(std::string path, std::string type, std::string allowed, std::string unit,
          Retunes reloadable, std::string description);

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
  d.parse = [at, b, strict, names, path](const Place& p, Config& c, Reporter& r) {
    const auto v = read_pair<T>(p, r, path, names, b, strict);
    if (!v) return false;
    at(c) = FieldOf<Access>{(*v)[0], (*v)[1]};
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

// The kinds with a shape of their own (param_kinds.cpp).

/// head.profile: a built-in name, or a path (contains '/' or ends in .yaml / .yml).
Decl head_profile(std::string path, std::string def, Retunes reloadable, std::string description);
/// head.tool: nulltool | flange_tool | [X, Y, Z, O, A, T] (mm, deg; TR394 2.1).
Decl head_tool(std::string path, Retunes reloadable, std::string description);
/// arm.dh: absent or ~ (the model's table), or 6 rows [d_mm, a_mm, alpha_deg, offset_deg, sign].
Decl arm_dh(std::string path, Retunes reloadable, std::string description);
/// arm.base, arm.t6: absent or ~ (the model's frame), or a relative location [X, Y, Z, O, A, T].
Decl arm_frame(std::string path, std::optional<std::array<double, 6>> ArmConfig::*field,
               Retunes reloadable, std::string description);

}  // namespace gazed::config::detail
