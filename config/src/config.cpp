// Names of the enumerations, the defaults, and the views of the parameter table (docs table,
// YAML dump). The table itself is params.cpp.

#include "param_table.hpp"

#include <algorithm>
#include <cctype>
#include <unordered_map>

namespace gazed::config {

std::string_view to_string(Protocol v) {
  switch (v) {
    case Protocol::robotalk: return "robotalk";
    case Protocol::probocom: return "probocom";
  }
  return "?";
}

std::string_view to_string(MotorTiming v) {
  switch (v) {
    case MotorTiming::configured: return "configured";
    case MotorTiming::learned: return "learned";
  }
  return "?";
}

std::string_view to_string(PollRequest v) {
  switch (v) {
    case PollRequest::location: return "L";
    case PollRequest::joints: return "J";
  }
  return "?";
}

std::string_view to_string(Parity v) {
  switch (v) {
    case Parity::none: return "none";
    case Parity::even: return "even";
    case Parity::odd: return "odd";
  }
  return "?";
}

std::string_view to_string(FlowControl v) {
  switch (v) {
    case FlowControl::none: return "none";
    case FlowControl::rtscts: return "rtscts";
    case FlowControl::xonxoff: return "xonxoff";
  }
  return "?";
}

std::string_view to_string(LogLevel v) {
  switch (v) {
    case LogLevel::trace: return "trace";
    case LogLevel::debug: return "debug";
    case LogLevel::info: return "info";
    case LogLevel::warn: return "warn";
    case LogLevel::error: return "error";
    case LogLevel::critical: return "critical";
    case LogLevel::off: return "off";
  }
  return "?";
}

std::string_view to_string(ToolKind v) {
  switch (v) {
    case ToolKind::nulltool: return "nulltool";
    case ToolKind::flange_tool: return "flange_tool";
    case ToolKind::custom: return "custom";
  }
  return "?";
}

std::string_view to_string(ArmModel v) {
  switch (v) {
    case ArmModel::rochester_lab: return "rochester-lab";
    case ArmModel::puma560: return "puma560";
    case ArmModel::custom: return "custom";
  }
  return "?";
}

kin::PumaModel ArmConfig::puma() const {
  kin::PumaModel m = model == ArmModel::rochester_lab ? kin::PumaModel::rochester_lab()
                     : model == ArmModel::puma560     ? kin::PumaModel::corke_puma560()
                                                      : kin::PumaModel{};
  if (dh) {
    for (std::size_t i = 0; i < 6; ++i) {
      const DhRow& r = (*dh)[i];
      m.links[i] = kin::DhLink{r.d_mm, r.a_mm, kin::deg_to_rad(r.alpha_deg),
                               kin::deg_to_rad(r.offset_deg), r.sign};
    }
  }
  if (base) m.lab_from_base = kin::relative_transform(kin::Loc::from_val(*base));
  // t6 is T6_from_DH-end (the end frame as a TOOL of T6); the model keeps its inverse.
  if (t6) m.dh_from_t6 = kin::rigid_inverse(kin::relative_transform(kin::Loc::from_val(*t6)));
  return m;
}

std::string_view to_string(Scenario v) {
  switch (v) {
    case Scenario::circle: return "circle";
    case Scenario::sweep_y: return "sweep-y";
    case Scenario::sweep_o: return "sweep-o";
    case Scenario::step: return "step";
    case Scenario::random: return "random";
    case Scenario::moving_target: return "moving-target";
    case Scenario::circle_swing: return "circle-swing";
    case Scenario::joint_circle: return "joint-circle";
  }
  return "?";
}

bool HeadConfig::profile_is_path() const { return detail::is_head_file_path(profile); }

Config defaults() {
  static const Config d = [] {
    Config c{};
    for (const detail::Decl& decl : detail::declarations()) decl.set_default(c);
    return c;
  }();
  return d;
}

const std::vector<ParamInfo>& parameters() {
  static const std::vector<ParamInfo> infos = [] {
    std::vector<ParamInfo> v;
    for (const detail::Decl& d : detail::declarations()) v.push_back(d.info);
    return v;
  }();
  return infos;
}

namespace {

// A markdown table cell: '|' escaped, code spans for the values.
std::string cell(std::string_view s) {
  std::string out;
  for (char ch : s) {
    if (ch == '|')
      out += "\\|";
    else
      out += ch;
  }
  return out;
}

std::string code(std::string_view s) {
  std::string out(1, '`');
  out += s.empty() ? std::string("\"\"") : cell(s);
  out += '`';
  return out;
}

}  // namespace

std::string to_yaml(const Config& config) {
  std::string out;
  std::vector<std::string> open;  // the sections the previous key sits in
  for (const detail::Decl& d : detail::declarations()) {
    std::vector<std::string> parts;
    std::string_view path = d.info.path;
    for (std::size_t dot; (dot = path.find('.')) != std::string_view::npos;
         path.remove_prefix(dot + 1))
      parts.emplace_back(path.substr(0, dot));
    std::size_t common = 0;
    while (common < open.size() && common < parts.size() && open[common] == parts[common]) ++common;
    open.resize(common);
    for (std::size_t i = common; i < parts.size(); ++i) {
      out += std::string(2 * i, ' ') + parts[i] + ":\n";
      open.push_back(parts[i]);
    }
    out += std::string(2 * parts.size(), ' ') + std::string(path) + ": " + d.format(config) + "\n";
  }
  return out;
}

std::string markdown_table() {
  std::string t =
      "| key | type | default | allowed | unit | reload | description |\n"
      "|---|---|---|---|---|---|---|\n";
  for (const ParamInfo& p : parameters()) {
    t += "| `" + p.path + "` | " + cell(p.type) + " | " + code(p.default_value) + " | " +
         cell(p.allowed) + " | " + cell(p.unit) + " | " + (p.reloadable ? "yes" : "no") + " | " +
         cell(p.description) + " |\n";
  }
  return t;
}

namespace detail {

bool is_head_file_path(std::string_view profile) {
  return profile.find('/') != std::string_view::npos || profile.ends_with(".yaml") ||
         profile.ends_with(".yml");
}

const Decl* find_declaration(std::string_view path) {
  static const std::unordered_map<std::string_view, const Decl*> index = [] {
    std::unordered_map<std::string_view, const Decl*> m;
    for (const Decl& d : declarations()) m.emplace(d.info.path, &d);
    return m;
  }();
  const auto it = index.find(path);
  return it == index.end() ? nullptr : it->second;
}

std::string join_path(std::string_view base_dir, std::string_view p) {
  std::string full =
      (p.starts_with('/') || base_dir.empty())
          ? std::string(p)
          : std::string(base_dir) + (base_dir.ends_with('/') ? "" : "/") + std::string(p);
  // Drop "./" segments so that the same file always reads the same.
  for (std::size_t pos; (pos = full.find("/./")) != std::string::npos;) full.erase(pos, 2);
  if (full.starts_with("./") && full.size() > 2) full.erase(0, 2);
  return full;
}

}  // namespace detail
}  // namespace gazed::config
