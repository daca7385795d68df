// The parameter kinds with a shape of their own (param_builders.hpp): the head's profile and
// TOOL, the arm's DH table and frames; and info(), which every builder starts from.

#include "param_builders.hpp"

#include "gazed/kinematics/head_geometry.hpp"

namespace gazed::config::detail {
namespace {

// The named TOOLs as VAL locations (X, Y, Z mm, O, A, T deg), TR259 3.2 and TR394 2.1.
constexpr std::array<double, 6> kNulltoolVal{0, 0, 0, 90, -90, 0};
constexpr std::array<double, 6> kFlangeToolVal{0, 0, 0, -180, 0, -90};

}  // namespace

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
Decl arm_frame(std::string path, std::optional<std::array<double, 6>> ArmConfig::*field,
               Retunes reloadable, std::string description) {
  Decl d = info(path, "frame",
                "~ (the model's), or [X, Y, Z, O, A, T] with |X|,|Y|,|Z| <= "
                "10000, O, A, T in [-360, 360]",
                "mm, deg", reloadable, std::move(description));
  d.set_default = [field](Config& c) { (c.arm.*field).reset(); };
  d.parse = [field, path](const Place& p, Config& c, Reporter& r) {
    if (!p.value.IsDefined() || p.value.IsNull()) {
      (c.arm.*field).reset();
      return true;
    }
    const Bounds<double> mm{-10000, 10000}, deg{-360, 360};
    const auto v =
        read_list<double, 6>(p, r, path, "~ or 6 numbers [X, Y, Z, O, A, T]",
                             {"X", "Y", "Z", "O", "A", "T"}, {mm, mm, mm, deg, deg, deg});
    if (!v) return false;
    c.arm.*field = *v;
    return true;
  };
  d.format = [field](const Config& c) {
    return c.arm.*field ? list_text(*(c.arm.*field)) : std::string("~");
  };
  return d;
}

}  // namespace gazed::config::detail
