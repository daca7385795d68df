// Head files (head_file.hpp), read with the readers and the error collector gazed.yaml's
// loader uses (yaml_read.hpp): the same mistake gets the same message in both.

#include "gazed/config/head_file.hpp"

#include "gazed/config/load.hpp"
#include "gazed/kinematics/transform.hpp"
#include "yaml_read.hpp"

#include <algorithm>
#include <fstream>
#include <limits>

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

using detail::Bounds;
using detail::Place;
using detail::Reporter;

std::string profile_list() {
  std::string names;
  for (const std::string& n : kin::head_profile_names()) names += (names.empty() ? "" : ", ") + n;
  return names;
}

constexpr double kHuge = std::numeric_limits<double>::max();
/// Largest |offset| accepted, mm: a head is not metres wide.
constexpr double kMaxHeadOffsetMm = 5000.0;

/// [min, max] in degrees into a range in radians; min < max, both within [-180, 180].
void read_range(const Place& p, const std::string& key, kin::AngleRange& into, Reporter& r) {
  const auto v = detail::read_pair<double>(p, r, key, {"min", "max"}, {-180, 180}, true);
  if (v) into = kin::AngleRange{kin::deg_to_rad((*v)[0]), kin::deg_to_rad((*v)[1])};
}

struct CameraKey {
  const char* name;
  double kin::CameraIntrinsics::*field;
  Bounds<double> bounds;
};
const CameraKey kCameraKeys[] = {
    {"f_px", &kin::CameraIntrinsics::f, {0, kHuge, true}},
    {"s", &kin::CameraIntrinsics::s, {0, kHuge, true}},
    {"phys_pixel_shift_px", &kin::CameraIntrinsics::phys_pixel_shift, {0, kHuge}},
};

void read_camera(const Place& p, kin::CameraIntrinsics& cam, Reporter& r) {
  if (!p.value.IsMap()) {
    r.error(p.mark(), "camera",
            "expected a mapping of f_px, s, phys_pixel_shift_px, got " + detail::describe(p.value));
    return;
  }
  std::vector<std::string> names;
  for (const CameraKey& k : kCameraKeys) names.emplace_back(k.name);
  detail::for_each_key(p.value, "camera", r, [&](const std::string& path, const Place& kv) {
    for (const CameraKey& k : kCameraKeys) {
      if (kv.key.Scalar() == k.name) {
        if (const auto v = detail::read_real_in(kv, r, path, k.bounds)) cam.*k.field = *v;
        return;
      }
    }
    r.error(kv.key.Mark(), path, detail::unknown_key(kv.key.Scalar(), names, "camera."));
  });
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

std::vector<std::string> known_keys() {
  std::vector<std::string> k{"base"};
  for (const OffsetKey& o : kOffsetKeys) k.emplace_back(o.name);
  k.insert(k.end(), {"camera", "tilt_range_deg", "pan_range_deg"});
  return k;
}

std::optional<kin::HeadGeometry> parse_root(const YAML::Node& root, Reporter& r) {
  const std::vector<std::string> known = known_keys();
  if (!root.IsMap()) {
    std::string list;
    for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
    r.error(root.IsDefined() && !root.IsNull() ? root.Mark() : YAML::Mark::null_mark(), "",
            "expected a mapping of head geometry keys (" + list + ")");
    return std::nullopt;
  }
  kin::HeadGeometry g;  // the tr394 defaults, replaced by `base` if given
  const YAML::Node base = root["base"];
  if (base) {
    const std::vector<std::string> profiles = kin::head_profile_names();
    const std::optional<kin::HeadGeometry> profile =
        base.IsScalar() ? kin::head_profile(base.Scalar()) : std::nullopt;
    if (profile) {
      g = *profile;
    } else if (base.IsScalar()) {
      r.error(base.Mark(), "base", detail::not_one_of(base.Scalar(), profiles));
    } else {
      r.error(base.Mark(), "base",
              "expected a profile name (" + profile_list() + "), got " + detail::describe(base));
    }
  }
  std::vector<std::string> seen;
  detail::for_each_key(root, "", r, [&](const std::string& key, const Place& kv) {
    seen.push_back(key);
    if (key == "base") return;
    if (key == "camera") return read_camera(kv, g.camera, r);
    if (key == "tilt_range_deg") return read_range(kv, key, g.tilt, r);
    if (key == "pan_range_deg") return read_range(kv, key, g.pan, r);
    for (const OffsetKey& o : kOffsetKeys) {
      if (key == o.name) {
        const Bounds<double> mm{-kMaxHeadOffsetMm, kMaxHeadOffsetMm};
        if (const auto v = detail::read_real_in(kv, r, key, mm)) g.*o.field = *v;
        return;
      }
    }
    r.error(kv.key.Mark(), key, detail::unknown_key(key, known));
  });
  if (!base) {
    for (const OffsetKey& o : kOffsetKeys) {
      if (std::find(seen.begin(), seen.end(), o.name) == seen.end())
        r.error(root.Mark(), o.name,
                "missing: give every offset, or `base: <profile>` to start from one of " +
                    profile_list());
    }
  }
  if (!r.empty()) return std::nullopt;
  return g;
}

HeadFileResult result_of(std::optional<kin::HeadGeometry> g, Reporter& r) {
  HeadFileResult result;
  if (g && r.empty()) {
    result.geometry = *g;
    return result;
  }
  for (const Error& e : r.take_errors()) result.errors.push_back(format(e));
  return result;
}

}  // namespace

HeadFileResult parse_head_yaml(std::string_view yaml_text, std::string_view source) {
  Reporter r{std::string(source)};
  const std::optional<YAML::Node> root = detail::parse_yaml(yaml_text, r);
  if (!root) return result_of(std::nullopt, r);
  try {
    return result_of(parse_root(*root, r), r);
  } catch (const YAML::Exception& e) {  // yaml-cpp may still throw on odd trees; never escape
    r.error(e.mark, "", "YAML error: " + e.msg);
  }
  return result_of(std::nullopt, r);
}

HeadFileResult load_head_file(const std::string& path) {
  Reporter r{path};
  const std::optional<std::string> text = detail::read_text_file(path, r);
  if (!text) return result_of(std::nullopt, r);
  return parse_head_yaml(*text, path);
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
