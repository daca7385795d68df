// Reading values out of a YAML file (yaml_read.hpp): the error collector and the scalar readers
// gazed.yaml, head files and the calibration file share.

#include "yaml_read.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <unordered_map>

namespace gazed::config::detail {

void Reporter::error(const YAML::Mark& mark, std::string key, std::string message) {
  Error e;
  e.file = file_;
  e.line = mark.line >= 0 ? mark.line + 1 : 0;
  e.column = mark.column >= 0 && mark.line >= 0 ? mark.column + 1 : 0;
  e.key = std::move(key);
  e.message = std::move(message);
  errors_.push_back(std::move(e));
}

void Reporter::error(std::string key, std::string message) {
  error(YAML::Mark::null_mark(), std::move(key), std::move(message));
}

std::optional<std::string> read_text_file(const std::string& path, Reporter& r) {
  // An ifstream opens a folder and reads nothing from it: an empty file, all defaults.
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    r.error("", "cannot read the file: it is a folder");
    return std::nullopt;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    r.error("", std::string("cannot read the file: ") + std::strerror(errno));
    return std::nullopt;
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) {
    r.error("", "error while reading the file");
    return std::nullopt;
  }
  return text.str();
}

std::optional<YAML::Node> parse_yaml(std::string_view text, Reporter& r) {
  try {
    return YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    r.error(e.mark, "", "YAML syntax error: " + e.msg);
  }
  return std::nullopt;
}

YAML::Mark Place::mark() const {
  if (value.IsDefined() && !value.IsNull() && value.Mark().line >= 0) return value.Mark();
  return key.Mark();
}

void for_each_key(const YAML::Node& map, const std::string& prefix, Reporter& r,
                  const std::function<void(const std::string& path, const Place& place)>& visit,
                  const std::function<void(const std::string& path)>& on_repeat) {
  std::unordered_map<std::string, int> first_line;
  for (auto it = map.begin(); it != map.end(); ++it) {
    const YAML::Node key = it->first;
    if (!key.IsScalar()) {
      r.error(key.Mark(), prefix, "a key must be a plain name, not a list or mapping");
      continue;
    }
    const std::string path = prefix.empty() ? key.Scalar() : prefix + "." + key.Scalar();
    if (const auto [f, inserted] = first_line.emplace(key.Scalar(), key.Mark().line + 1);
        !inserted) {
      r.error(key.Mark(), path, duplicate_key(f->second));
      if (on_repeat) on_repeat(path);
      continue;
    }
    visit(path, Place{key, it->second});
  }
}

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

std::string quote(std::string_view s) {
  std::string out = "\"";
  for (char ch : s) {
    const auto u = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (u < 0x20 || u == 0x7f) {
      static constexpr char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[u >> 4];
      out += kHex[u & 0xf];
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

std::string number_text(double v) {
  if (std::abs(v) < 1e15 && v == std::trunc(v)) return std::to_string(static_cast<std::int64_t>(v));
  std::array<char, 32> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), res.ptr);
}
std::string number_text(std::int64_t v) { return std::to_string(v); }
std::string number_text(int v) { return std::to_string(v); }

namespace {

// A plain (unquoted) scalar, or one explicitly tagged with one of `tags` (e.g. !!int).
bool is_plain_or_tagged(const YAML::Node& n, std::initializer_list<std::string_view> tags) {
  if (!n.IsScalar()) return false;
  if (n.Tag() == "?") return true;
  return std::find(tags.begin(), tags.end(), n.Tag()) != tags.end();
}

// YAML's spellings of infinity and NaN (.inf, .NaN, ...) and strtod's (inf, nan, infinity), in
// any case, with a sign.
bool is_non_finite_spelling(std::string_view s) {
  std::string lower;
  for (char ch : s)
    lower.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(ch))));
  if (!lower.empty() && (lower.front() == '+' || lower.front() == '-')) lower.erase(0, 1);
  return lower == ".inf" || lower == ".nan" || lower == "inf" || lower == "nan" ||
         lower == "infinity";
}

// The scalar of a number node, without a leading '+' (from_chars refuses it); nullopt (and
// reported) when the node is not a number's scalar.
std::optional<std::string_view> number_scalar(const YAML::Node& n, const YAML::Mark& mark,
                                              Reporter& r, const std::string& key,
                                              const std::string& what, const char* expected) {
  if (!is_plain_or_tagged(n, {"tag:yaml.org,2002:int", "tag:yaml.org,2002:float"})) {
    r.error(mark, key, what + "expected " + expected + ", got " + describe(n));
    return std::nullopt;
  }
  std::string_view s = n.Scalar();
  if (s.size() > 1 && s.front() == '+' && s[1] != '-' && s[1] != '+') s.remove_prefix(1);
  return s;
}

}  // namespace

std::optional<double> read_real(const YAML::Node& n, const YAML::Mark& mark, Reporter& r,
                                const std::string& key, const std::string& what) {
  const auto s = number_scalar(n, mark, r, key, what, "a number");
  if (!s) return std::nullopt;
  const std::string not_finite = what + "'" + n.Scalar() + "' is not a finite number";
  if (is_non_finite_spelling(*s)) {
    r.error(mark, key, not_finite);
    return std::nullopt;
  }
  double v = 0;
  const auto [end, ec] = std::from_chars(s->data(), s->data() + s->size(), v);
  if (ec == std::errc::result_out_of_range || (ec == std::errc{} && !std::isfinite(v))) {
    r.error(mark, key, not_finite);
    return std::nullopt;
  }
  if (ec != std::errc{} || end != s->data() + s->size()) {
    r.error(mark, key, what + "expected a number, got " + describe(n));
    return std::nullopt;
  }
  return v;
}

std::optional<std::int64_t> read_integer(const YAML::Node& n, const YAML::Mark& mark, Reporter& r,
                                         const std::string& key, const std::string& what) {
  const auto s = number_scalar(n, mark, r, key, what, "an integer");
  if (!s) return std::nullopt;
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(s->data(), s->data() + s->size(), v);
  if (ec == std::errc::result_out_of_range) {
    r.error(mark, key, what + "'" + n.Scalar() + "' is too large for an integer");
    return std::nullopt;
  }
  if (ec != std::errc{} || end != s->data() + s->size()) {
    r.error(mark, key, what + "expected an integer, got " + describe(n));
    return std::nullopt;
  }
  return v;
}

std::optional<double> read_real_in(const Place& p, Reporter& r, const std::string& key,
                                   const Bounds<double>& b) {
  const auto v = read_real(p.value, p.mark(), r, key);
  if (!v || !check_bounds(*v, b, p.mark(), r, key)) return std::nullopt;
  return v;
}

std::optional<std::string> read_string(const Place& p, Reporter& r, const std::string& key,
                                       const std::string& expected) {
  if (!p.value.IsDefined() || p.value.IsNull()) return std::string();
  if (!p.value.IsScalar()) {
    r.error(p.mark(), key, "expected " + expected + ", got " + describe(p.value));
    return std::nullopt;
  }
  return p.value.Scalar();
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  const auto lower = [](char ch) { return std::tolower(static_cast<unsigned char>(ch)); };
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && lower(a[i - 1]) == lower(b[j - 2]) &&
          lower(a[i - 2]) == lower(b[j - 1]))
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[n][m];
}

std::optional<std::string> nearest(std::string_view value, const std::vector<std::string>& names) {
  const std::string* best = nullptr;
  std::size_t best_d = std::string::npos;
  for (const std::string& n : names) {
    const std::size_t d = edit_distance(value, n);
    if (d < best_d) {
      best_d = d;
      best = &n;
    }
  }
  if (best == nullptr || best_d > std::max<std::size_t>(2, value.size() / 3)) return std::nullopt;
  return *best;
}

namespace {

std::string comma_list(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + names[i];
  return s;
}

}  // namespace

std::string not_one_of(const std::string& value, const std::vector<std::string>& names) {
  std::string msg = quote(value) + " is not one of " + comma_list(names);
  if (const auto best = nearest(value, names)) msg += " (did you mean " + *best + "?)";
  return msg;
}

std::string unknown_key(std::string_view name, const std::vector<std::string>& known,
                        std::string_view prefix) {
  if (const auto best = nearest(name, known))
    return "unknown key (did you mean " + std::string(prefix) + *best + "?)";
  return "unknown key; the keys are " + comma_list(known);
}

std::string duplicate_key(int first_line) {
  return "duplicate key (first given on line " + std::to_string(first_line) + ")";
}

std::string count_text(std::size_t n) {
  return std::to_string(n) + (n == 1 ? " number" : " numbers");
}

}  // namespace gazed::config::detail
