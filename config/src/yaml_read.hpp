#pragma once
// Internal: reading values out of a YAML file, shared by every file config/ reads (gazed.yaml,
// head files, the calibration file): one error collector and one reader per kind of scalar, so
// that the same mistake gets the same message, "<file>:<line>: <key>: <message>", wherever it
// is made (docs/config.md "Writing values").

#include "gazed/config/load.hpp"

#include <yaml-cpp/yaml.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace gazed::config::detail {

/// Collects the errors of one file, each placed at a YAML mark (0-based in yaml-cpp).
/// `base_dir` is the folder relative paths in the file are taken from (gazed.yaml's paths).
class Reporter {
 public:
  explicit Reporter(std::string file, std::string base_dir = {})
      : file_(std::move(file)), base_dir_(std::move(base_dir)) {}

  void error(const YAML::Mark& mark, std::string key, std::string message);
  /// An error with no place in the file (a missing key, a rule between defaulted keys).
  void error(std::string key, std::string message);

  const std::string& base_dir() const { return base_dir_; }
  bool empty() const { return errors_.empty(); }
  std::vector<Error> take_errors() { return std::move(errors_); }

 private:
  std::string file_;
  std::string base_dir_;
  std::vector<Error> errors_;
};

/// The text of the file at `path`; a file that cannot be read is reported ("cannot read the
/// file: <reason>", no line) and gives nullopt.
std::optional<std::string> read_text_file(const std::string& path, Reporter& r);

/// The YAML tree of `text`; a syntax error is reported at its place ("YAML syntax error: ...")
/// and gives nullopt.
std::optional<YAML::Node> parse_yaml(std::string_view text, Reporter& r);

/// A key and its value as found in the file. Errors about the value go to the value's mark,
/// or to the key's when the value is empty (yaml-cpp marks an empty value on the next line).
struct Place {
  YAML::Node key;
  YAML::Node value;
  YAML::Mark mark() const;
};

/// Calls visit(path, place) for every key of the mapping `map` in file order, path being
/// prefix.key ("camera.f_px"; the key alone for an empty prefix). A key that is not a plain
/// name ("a key must be a plain name, not a list or mapping") or that repeats an earlier one
/// (duplicate_key) is reported and skipped; a repeated one is also passed to on_repeat.
void for_each_key(const YAML::Node& map, const std::string& prefix, Reporter& r,
                  const std::function<void(const std::string& path, const Place& place)>& visit,
                  const std::function<void(const std::string& path)>& on_repeat = {});

/// What a node is, for messages: "nothing", "a list", "a mapping", "the quoted string \"x\"",
/// "'x'".
std::string describe(const YAML::Node& n);

/// A YAML double-quoted string.
std::string quote(std::string_view s);

/// Shortest text that reads back to the same number; whole numbers without an exponent.
std::string number_text(double v);
std::string number_text(std::int64_t v);
std::string number_text(int v);

/// Reads a number from a plain (or !!int / !!float tagged) scalar; anything else is reported
/// at `mark` under `key`, the message prefixed with `what` ("" or e.g. "y: "): "expected a
/// number, got ...", "'.inf' is not a finite number" (every spelling of infinity and NaN, and
/// what overflows a double), "expected an integer, got '1.5'", "'...' is too large for an
/// integer". A leading '+' is allowed.
std::optional<double> read_real(const YAML::Node& n, const YAML::Mark& mark, Reporter& r,
                                const std::string& key, const std::string& what = "");
std::optional<std::int64_t> read_integer(const YAML::Node& n, const YAML::Mark& mark, Reporter& r,
                                         const std::string& key, const std::string& what = "");

/// read_integer for integral T, read_real for double.
template <class T>
std::optional<T> read_number(const YAML::Node& n, const YAML::Mark& mark, Reporter& r,
                             const std::string& key, const std::string& what = "") {
  if constexpr (std::is_integral_v<T>) {
    const auto v = read_integer(n, mark, r, key, what);
    return v ? std::optional<T>(static_cast<T>(*v)) : std::nullopt;
  } else {
    return read_real(n, mark, r, key, what);
  }
}

/// Inclusive bounds [min, max]; with min_exclusive (min, ...], with max_exclusive [..., max).
template <class T>
struct Bounds {
  T min;
  T max;
  bool min_exclusive = false;
  bool max_exclusive = false;
};

/// "[0, 1]", "(0, 4)" ...
template <class T>
std::string bounds_text(const Bounds<T>& b) {
  return (b.min_exclusive ? "(" : "[") + number_text(b.min) + ", " + number_text(b.max) +
         (b.max_exclusive ? ")" : "]");
}

/// Reports "<v> is below the minimum <min>" (or "must be greater than", "is above the
/// maximum", "must be less than") and returns false when v is outside b.
template <class T>
bool check_bounds(T v, const Bounds<T>& b, const YAML::Mark& mark, Reporter& r,
                  const std::string& key, const std::string& what = "") {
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

/// A number within bounds, or nullopt (reported).
std::optional<double> read_real_in(const Place& p, Reporter& r, const std::string& key,
                                   const Bounds<double>& b);

/// A string value: any scalar; an empty value reads as "". `expected` names what was wanted
/// in the message for a list or mapping ("expected a path, got a list").
std::optional<std::string> read_string(const Place& p, Reporter& r, const std::string& key,
                                       const std::string& expected);

/// Edit distance with adjacent transpositions (optimal string alignment), case-insensitive.
std::size_t edit_distance(std::string_view a, std::string_view b);

/// The name of `names` nearest to `value` if it is near enough to be a slip of the keyboard.
std::optional<std::string> nearest(std::string_view value, const std::vector<std::string>& names);

/// "\"x\" is not one of a, b, c (did you mean b?)"
std::string not_one_of(const std::string& value, const std::vector<std::string>& names);

/// "unknown key (did you mean <prefix><nearest>?)", or "unknown key; the keys are a, b, c".
std::string unknown_key(std::string_view name, const std::vector<std::string>& known,
                        std::string_view prefix = {});

/// "duplicate key (first given on line N)", with N 1-based.
std::string duplicate_key(int first_line);

/// "[x, y, z]" from the element names.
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

/// "1 number", "3 numbers".
std::string count_text(std::size_t n);

/// A flow list of exactly N numbers of type T: a wrong shape is "expected <expected>, got
/// ..."; each element is read wide (int64 or double, so nothing wraps), checked against its
/// bounds and reported at its own column with its name ("z: ..."), then narrowed.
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

/// A pair [low, high] (names e.g. {"min", "max"}), each in b, with low < high (strict) or
/// low <= high: "min 40 must be below max -40".
template <class T>
std::optional<std::array<T, 2>> read_pair(const Place& p, Reporter& r, const std::string& key,
                                          const std::array<const char*, 2>& names,
                                          const Bounds<double>& b, bool strict) {
  const auto v =
      read_list<T, 2>(p, r, key, "2 numbers " + shape_text(names), names, same_bounds<2>(b));
  if (!v) return std::nullopt;
  if (strict ? !((*v)[0] < (*v)[1]) : (*v)[0] > (*v)[1]) {
    r.error(p.mark(), key,
            std::string(names[0]) + " " + number_text((*v)[0]) + " must be " +
                (strict ? "below " : "at most ") + names[1] + " " + number_text((*v)[1]));
    return std::nullopt;
  }
  return v;
}

}  // namespace gazed::config::detail
