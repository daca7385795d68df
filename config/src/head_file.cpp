#include "gazed/config/head_file.hpp"

#include "gazed/kinematics/transform.hpp"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

namespace gazed::config {

std::string HeadFileResult::error_message() const {
  std::string out;
  for (const std::string& e : errors) {
    if (!out.empty()) out += "; ";
    out += e;
  }
  return out;
}

namespace {

std::string profile_list() {
  std::string names;
  for (const std::string& n : kin::head_profile_names()) names += (names.empty() ? "" : ", ") + n;
  return names;
}

/// Collects "<source>:<line>: <message>" for one file.
class Problems {
 public:
  explicit Problems(std::string_view source) : source_(source) {}
  void add(const YAML::Mark& mark, const std::string& message) {
    std::string where(source_);
    if (!mark.is_null()) where.append(":").append(std::to_string(mark.line + 1));
    where.append(": ").append(message);
    errors_.push_back(std::move(where));
  }
  bool empty() const { return errors_.empty(); }
  std::vector<std::string> take() { return std::move(errors_); }

 private:
  std::string_view source_;
  std::vector<std::string> errors_;
};

/// A plain (unquoted) YAML scalar as a finite double, or an error message.
std::optional<double> number_of(const YAML::Node& node, const std::string& key, Problems& problems) {
  if (!node.IsScalar()) {
    problems.add(node.Mark(), key + ": expected a number, got a " +
                                  (node.IsSequence() ? "list" : node.IsMap() ? "mapping" : "null"));
    return std::nullopt;
  }
  const std::string& text = node.Scalar();
  if (node.Tag() == "!") {  // yaml-cpp tags quoted scalars "!": a string, not a number
    problems.add(node.Mark(), key + ": expected a number, got the string \"" + text + "\"");
    return std::nullopt;
  }
  static const std::set<std::string> yaml_non_finite = {".nan", ".NaN", ".NAN", ".inf", ".Inf",
                                                        ".INF", "+.inf", "+.Inf", "+.INF",
                                                        "-.inf", "-.Inf", "-.INF"};
  if (yaml_non_finite.count(text) != 0) {
    problems.add(node.Mark(), key + ": must be finite, got " + text);
    return std::nullopt;
  }
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (first != last && *first == '+') ++first;
  double value = 0;
  const auto [end, ec] = std::from_chars(first, last, value);
  if (ec == std::errc::result_out_of_range) {
    problems.add(node.Mark(), key + ": " + text + " is out of the range of a double");
    return std::nullopt;
  }
  if (ec != std::errc() || end != last || first == last) {
    problems.add(node.Mark(), key + ": expected a number, got '" + text + "'");
    return std::nullopt;
  }
  if (!std::isfinite(value)) {
    problems.add(node.Mark(), key + ": must be finite, got " + text);
    return std::nullopt;
  }
  return value;
}

void read_offset(const YAML::Node& node, const std::string& key, double& into, Problems& problems) {
  const std::optional<double> v = number_of(node, key, problems);
  if (!v) return;
  if (std::abs(*v) > kMaxHeadOffsetMm) {
    std::ostringstream msg;
    msg << key << ": " << *v << " mm is out of range [-" << kMaxHeadOffsetMm << ", "
        << kMaxHeadOffsetMm << "]";
    problems.add(node.Mark(), msg.str());
    return;
  }
  into = *v;
}

/// [min, max] in degrees into a range in radians; min < max, both within [-180, 180].
void read_range(const YAML::Node& node, const std::string& key, kin::AngleRange& into,
                Problems& problems) {
  if (!node.IsSequence() || node.size() != 2) {
    problems.add(node.Mark(), key + ": expected a list [min, max] of two numbers (degrees)");
    return;
  }
  const std::optional<double> lo = number_of(node[0], key + "[0]", problems);
  const std::optional<double> hi = number_of(node[1], key + "[1]", problems);
  if (!lo || !hi) return;
  if (!(*lo < *hi) || *lo < -180.0 || *hi > 180.0) {
    std::ostringstream msg;
    msg << key << ": [" << *lo << ", " << *hi << "] must have -180 <= min < max <= 180";
    problems.add(node.Mark(), msg.str());
    return;
  }
  into = kin::AngleRange{kin::deg_to_rad(*lo), kin::deg_to_rad(*hi)};
}

void read_camera(const YAML::Node& node, kin::CameraIntrinsics& cam, Problems& problems) {
  if (!node.IsMap()) {
    problems.add(node.Mark(), "camera: expected a mapping with f_px, s, phys_pixel_shift_px");
    return;
  }
  std::set<std::string> seen;
  for (const auto& kv : node) {
    const std::string key = kv.first.Scalar();
    const std::string full = "camera." + key;
    if (!seen.insert(key).second) {
      problems.add(kv.first.Mark(), full + ": repeated key");
      continue;
    }
    double* field = key == "f_px"                  ? &cam.f
                    : key == "s"                   ? &cam.s
                    : key == "phys_pixel_shift_px" ? &cam.phys_pixel_shift
                                                   : nullptr;
    if (field == nullptr) {
      problems.add(kv.first.Mark(), "unknown key '" + full + "' (known: f_px, s, phys_pixel_shift_px)");
      continue;
    }
    const std::optional<double> v = number_of(kv.second, full, problems);
    if (!v) continue;
    const bool positive_required = key != "phys_pixel_shift_px";
    if (positive_required ? !(*v > 0.0) : !(*v >= 0.0)) {
      problems.add(kv.second.Mark(), full + ": must be " + (positive_required ? "> 0" : ">= 0") +
                                         ", got " + kv.second.Scalar());
      continue;
    }
    *field = *v;
  }
}

struct OffsetKey {
  const char* name;
  double kin::HeadGeometry::*field;
};
constexpr OffsetKey kOffsetKeys[] = {
    {"alt_offset_mm", &kin::HeadGeometry::alt_offset},
    {"tool_x_offset_mm", &kin::HeadGeometry::tool_x_offset},
    {"tool_y_offset_mm", &kin::HeadGeometry::tool_y_offset},
    {"tool_z_offset_mm", &kin::HeadGeometry::tool_z_offset},
    {"left_offset_mm", &kin::HeadGeometry::left_offset},
    {"right_offset_mm", &kin::HeadGeometry::right_offset},
    {"az_offset_mm", &kin::HeadGeometry::az_offset},
};

std::string known_keys() {
  std::string k = "base";
  for (const OffsetKey& o : kOffsetKeys) k += std::string(", ") + o.name;
  return k + ", camera, tilt_range_deg, pan_range_deg";
}

HeadFileResult parse_root(const YAML::Node& root, Problems& problems) {
  HeadFileResult result;
  if (!root.IsMap()) {
    problems.add(root.IsDefined() && !root.IsNull() ? root.Mark() : YAML::Mark::null_mark(),
                 "expected a mapping of head geometry keys (" + known_keys() + ")");
    result.errors = problems.take();
    return result;
  }
  kin::HeadGeometry g;  // the tr394 defaults, replaced by `base` if given
  bool has_base = false;
  if (const YAML::Node base = root["base"]) {
    has_base = true;
    const std::optional<kin::HeadGeometry> profile =
        base.IsScalar() ? kin::head_profile(base.Scalar()) : std::nullopt;
    if (profile) {
      g = *profile;
    } else {
      problems.add(base.Mark(), "base: unknown profile '" + (base.IsScalar() ? base.Scalar() : "") +
                                    "' (known: " + profile_list() + ")");
    }
  }
  std::set<std::string> seen;
  for (const auto& kv : root) {
    if (!kv.first.IsScalar()) {
      problems.add(kv.first.Mark(), "keys must be plain names");
      continue;
    }
    const std::string key = kv.first.Scalar();
    if (!seen.insert(key).second) {
      problems.add(kv.first.Mark(), key + ": repeated key");
      continue;
    }
    if (key == "base") continue;
    if (key == "camera") {
      read_camera(kv.second, g.camera, problems);
      continue;
    }
    if (key == "tilt_range_deg") {
      read_range(kv.second, key, g.tilt, problems);
      continue;
    }
    if (key == "pan_range_deg") {
      read_range(kv.second, key, g.pan, problems);
      continue;
    }
    bool known = false;
    for (const OffsetKey& o : kOffsetKeys) {
      if (key == o.name) {
        read_offset(kv.second, key, g.*o.field, problems);
        known = true;
      }
    }
    if (!known) problems.add(kv.first.Mark(), "unknown key '" + key + "' (known: " + known_keys() + ")");
  }
  if (!has_base) {
    for (const OffsetKey& o : kOffsetKeys) {
      if (seen.count(o.name) == 0)
        problems.add(root.Mark(), std::string("missing key ") + o.name +
                                      " (give every offset, or `base: <profile>` to start from one of " +
                                      profile_list() + ")");
    }
  }
  if (problems.empty()) {
    result.geometry = g;
  } else {
    result.errors = problems.take();
  }
  return result;
}

}  // namespace

HeadFileResult parse_head_yaml(std::string_view yaml_text, std::string_view source) {
  Problems problems(source);
  try {
    const YAML::Node root = YAML::Load(std::string(yaml_text));
    return parse_root(root, problems);
  } catch (const YAML::Exception& e) {
    problems.add(e.mark, "YAML syntax error: " + e.msg);
  }
  HeadFileResult result;
  result.errors = problems.take();
  return result;
}

HeadFileResult load_head_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    HeadFileResult result;
    result.errors.push_back(path + ": cannot open head file: " + std::strerror(err));
    return result;
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) {
    HeadFileResult result;
    result.errors.push_back(path + ": cannot read head file");
    return result;
  }
  return parse_head_yaml(text.str(), path);
}

HeadFileResult resolve_head_profile(std::string_view profile_or_path) {
  if (std::optional<kin::HeadGeometry> g = kin::head_profile(profile_or_path)) {
    HeadFileResult result;
    result.geometry = *g;
    return result;
  }
  const std::string path(profile_or_path);
  std::ifstream probe(path);
  if (!probe) {
    HeadFileResult result;
    result.errors.push_back("'" + path + "' is neither a head profile (" + profile_list() +
                            ") nor a readable head file");
    return result;
  }
  return load_head_file(path);
}

}  // namespace gazed::config
