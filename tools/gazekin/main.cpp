// gazekin: the kinematics library (kinematics/, docs/kinematics.md) on the command line.
//
// Every subcommand prints one JSON object on stdout and exits 0, or prints one line
// "gazekin: <argument>: <what is wrong>" on stderr, nothing on stdout, and exits 2.
// Units at this boundary: mm and degrees (VAL's), except the Jacobian (rad per mm, rad per rad).
// The subcommands and their JSON keys are a contract: outside checks call them.

#include "gazed/common/cli.hpp"
#include "gazed/config/head_file.hpp"
#include "gazed/config/load.hpp"
#include "gazed/kinematics/puma.hpp"
#include "gazed/kinematics/camera.hpp"
#include "gazed/kinematics/head.hpp"
#include "gazed/kinematics/loc.hpp"

#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

namespace kin = gazed::kin;
using nlohmann::json;

/// Bad input: the message names the argument. Reported on stderr with exit status 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

constexpr int kExitBadInput = gazed::cli::kExitUsage;

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return std::string(s.substr(b, e - b + 1));
}

std::string fmt(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

/// "a,b,c" into exactly `expected` finite numbers; errors name `option`.
std::vector<double> parse_numbers(const std::string& option, const std::string& text,
                                  std::size_t expected) {
  std::vector<std::string> items;
  if (!trim(text).empty()) {
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = text.find(',', start);
      items.push_back(trim(std::string_view(text).substr(
          start, comma == std::string::npos ? std::string::npos : comma - start)));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }
  if (items.size() != expected) {
    throw UsageError(option + ": expected " + std::to_string(expected) + " numbers, got " +
                     std::to_string(items.size()));
  }
  std::vector<double> values;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string& item = items[i];
    const std::string which = "number " + std::to_string(i + 1) + " of " + std::to_string(expected);
    if (item.empty()) throw UsageError(option + ": " + which + " is empty");
    const char* first = item.data();
    const char* last = item.data() + item.size();
    if (*first == '+') ++first;
    double v = 0;
    const auto [end, ec] = std::from_chars(first, last, v);
    if (ec == std::errc::result_out_of_range)
      throw UsageError(option + ": " + which + " ('" + item + "') is out of the range of a double");
    if (ec != std::errc() || end != last || first == last)
      throw UsageError(option + ": " + which + " ('" + item + "') is not a number");
    if (!std::isfinite(v))
      throw UsageError(option + ": " + which + " ('" + item + "') is not finite");
    values.push_back(v);
  }
  return values;
}

kin::Loc parse_loc(const std::string& option, const std::string& text) {
  const std::vector<double> v = parse_numbers(option, text, 6);
  return kin::Loc::from_val(v[0], v[1], v[2], v[3], v[4], v[5]);
}

kin::Vec3 parse_vec3(const std::string& option, const std::string& text) {
  const std::vector<double> v = parse_numbers(option, text, 3);
  return kin::Vec3(v[0], v[1], v[2]);
}

kin::Vec2 parse_vec2(const std::string& option, const std::string& text) {
  const std::vector<double> v = parse_numbers(option, text, 2);
  return kin::Vec2(v[0], v[1]);
}

kin::HeadAngles parse_head_angles(const std::string& option, const std::string& text) {
  const std::vector<double> v = parse_numbers(option, text, 3);
  return kin::HeadAngles{kin::deg_to_rad(v[0]), kin::deg_to_rad(v[1]), kin::deg_to_rad(v[2])};
}

json matrix_json(const Eigen::Matrix4d& m) {
  json rows = json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  return rows;
}

json vec_json(const Eigen::VectorXd& v) {
  json out = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v(i));
  return out;
}

/// A result must be finite before it is printed (huge inputs can overflow).
void require_finite(const json& j, const std::string& blame) {
  if (j.is_number_float() && !std::isfinite(j.get<double>()))
    throw UsageError(blame + ": the result is not finite (input too large?)");
  if (j.is_array() || j.is_object())
    for (const auto& child : j) require_finite(child, blame);
}

/// Options shared by the subcommands; each subcommand registers the ones it uses.
struct Options {
  std::string loc, target, matrix, head_angles, point, pixel_left, pixel_right;
  std::string method = "pseudoinverse";
  std::string profile, head_file, tool;
  std::string joints, config_path;               ///< fk
  std::string head_file_option = "--head-file";  ///< the name the geometry file was given by
  double tolerance = 1e-6;
  bool allow_out_of_range = false;
};

kin::HeadModel head_model(const Options& o) {
  kin::HeadGeometry geometry;  // the tr394 default set (ERRATA.md)
  if (!o.head_file.empty()) {
    const gazed::config::HeadFileResult r = gazed::config::load_head_file(o.head_file);
    if (!r.ok()) throw UsageError(o.head_file_option + ": " + r.error_message());
    geometry = *r.geometry;
  } else if (!o.profile.empty()) {
    const gazed::config::HeadFileResult r = gazed::config::resolve_head_profile(o.profile);
    if (!r.ok()) throw UsageError("--profile: " + r.error_message());
    geometry = *r.geometry;
  }
  const kin::Loc tool = o.tool.empty() ? kin::nulltool() : parse_loc("--tool", o.tool);
  return kin::HeadModel(geometry, tool);
}

void add_loc(CLI::App* sub, Options& o) {
  sub->add_option("--loc", o.loc, "VAL location of TOOL: X,Y,Z (mm),O,A,T (deg)")->required();
}

/// --profile NAME|PATH, the geometry file option, and --tool.
void add_geometry(CLI::App* sub, Options& o, const std::string& file_option_names) {
  CLI::Option* profile =
      sub->add_option("--profile", o.profile,
                      "head constants: tr394 (default), tr394-text, tr259, or a head file path");
  CLI::Option* file = sub->add_option(file_option_names, o.head_file,
                                      "head geometry YAML file (config/head_file.hpp format)");
  profile->excludes(file);
  sub->add_option(
      "--tool", o.tool,
      "VAL's TOOL setting relative to T6: X,Y,Z,O,A,T (default NULLTOOL 0,0,0,90,-90,0)");
}

std::string range_text(const kin::AngleRange& r) {
  return "[" + fmt(kin::rad_to_deg(r.min)) + ", " + fmt(kin::rad_to_deg(r.max)) + "] deg";
}

/// Turns a non-ok aim into the one-line message of the contract.
void check_aim(const kin::AimResult& aim, const kin::HeadGeometry& g, bool allow_out_of_range) {
  const kin::HeadAngles& a = aim.angles;
  switch (aim.status) {
    case kin::AimStatus::ok: return;
    case kin::AimStatus::non_finite_input: throw UsageError("--loc/--target: not finite");
    case kin::AimStatus::inside_tilt_circle:
      throw UsageError(
          "--target: unreachable: within |ALT_OFFSET| = " + fmt(std::abs(g.alt_offset)) +
          " mm of the tilt axis, no optic axis passes through it");
    case kin::AimStatus::behind_head:
      throw UsageError("--target: unreachable: behind the head (or behind a camera's pan axis)");
    case kin::AimStatus::tilt_out_of_range:
      if (allow_out_of_range) return;
      throw UsageError("--target: tilt " + fmt(kin::rad_to_deg(a.tilt)) +
                       " deg is outside the tilt range " + range_text(g.tilt) +
                       " (--allow-out-of-range prints it anyway)");
    case kin::AimStatus::pan_out_of_range:
      if (allow_out_of_range) return;
      throw UsageError("--target: pans " + fmt(kin::rad_to_deg(a.pan_left)) + ", " +
                       fmt(kin::rad_to_deg(a.pan_right)) +
                       " deg are not both inside the pan range " + range_text(g.pan) +
                       " (--allow-out-of-range prints them anyway)");
  }
  throw UsageError("--target: cannot aim");
}

json cmd_loc2mat(const Options& o) {
  return {{"matrix", matrix_json(kin::lab_from_tool(parse_loc("--loc", o.loc)).matrix())}};
}

json cmd_mat2loc(const Options& o) {
  const std::vector<double> v = parse_numbers("--matrix", o.matrix, 16);
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = v[static_cast<std::size_t>(4 * r + c)];
  const Eigen::RowVector4d last = m.row(3);
  if ((last - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > o.tolerance)
    throw UsageError("--matrix: not a rigid transform: the last row must be 0,0,0,1");
  const kin::Mat3 r = m.topLeftCorner<3, 3>();
  const double orth = (r.transpose() * r - kin::Mat3::Identity()).cwiseAbs().maxCoeff();
  if (orth > o.tolerance)
    throw UsageError(
        "--matrix: not a rigid transform: the rotation part is not orthonormal (max |R^T R - I| "
        "= " +
        fmt(orth) + " > " + fmt(o.tolerance) + ")");
  if (r.determinant() < 0)
    throw UsageError("--matrix: not a rigid transform: the rotation part is a reflection (det -1)");
  if (!kin::is_rigid(m, o.tolerance)) throw UsageError("--matrix: not a rigid transform");
  const std::array<double, 6> loc =
      kin::loc_from_lab_from_tool(kin::transform_from_matrix(m)).to_val();
  return {{"loc", loc}};
}

/// fk: VAL's location of TOOL for a precision point, with the arm of a gazed configuration
/// (arm.model/dh/base/t6 and head.tool; docs/kinematics.md "Checking a DH table"): what VAL's
/// WHERE prints as X, Y, Z, O, A, T for those joints, if the table is the arm's.
json cmd_fk(const Options& o) {
  const std::vector<double> q_deg = parse_numbers("--joints", o.joints, 6);
  const auto loaded = o.config_path.empty() ? gazed::config::parse_config("", "defaults")
                                            : gazed::config::load_config_file(o.config_path);
  if (!loaded.ok()) {
    const auto m = loaded.messages();
    throw UsageError("--config: " + (m.empty() ? std::string("invalid") : m.front()));
  }
  const gazed::config::Config& c = *loaded.config;
  std::array<double, 6> q{};
  for (std::size_t i = 0; i < 6; ++i) q[i] = kin::deg_to_rad(q_deg[i]);
  const kin::Loc loc = c.arm.puma().loc_from_joints(q, c.head.tool());
  return {{"loc", loc.to_val()},
          {"arm_model", std::string(gazed::config::to_string(c.arm.model))},
          {"tool", c.head.tool().to_val()}};
}

json cmd_aim(const Options& o) {
  const kin::HeadModel head = head_model(o);
  const kin::AimResult aim = head.aim(parse_loc("--loc", o.loc), parse_vec3("--target", o.target));
  check_aim(aim, head.geometry(), o.allow_out_of_range);
  return {{"tilt_deg", kin::rad_to_deg(aim.angles.tilt)},
          {"pan_left_deg", kin::rad_to_deg(aim.angles.pan_left)},
          {"pan_right_deg", kin::rad_to_deg(aim.angles.pan_right)}};
}

json cmd_jacobian(const Options& o) {
  const kin::HeadModel head = head_model(o);
  const kin::AimWithJacobian aj =
      head.aim_and_jacobian(parse_loc("--loc", o.loc), parse_vec3("--target", o.target));
  check_aim(aj.aim, head.geometry(), o.allow_out_of_range);
  json rows = json::array();
  for (int r = 0; r < 3; ++r) {
    json row = json::array();
    for (int c = 0; c < 6; ++c) row.push_back(aj.jacobian(r, c));
    rows.push_back(row);
  }
  return {{"rows", {"tilt", "pan_left", "pan_right"}},
          {"cols", {"x", "y", "z", "o", "a", "t"}},
          {"J", rows}};
}

json cmd_camera(const Options& o) {
  const kin::HeadModel head = head_model(o);
  const kin::Loc loc = parse_loc("--loc", o.loc);
  const kin::HeadAngles angles = parse_head_angles("--head", o.head_angles);
  return {
      {"camera_left", matrix_json(head.lab_from_camera(loc, angles, kin::Side::left).matrix())},
      {"camera_right", matrix_json(head.lab_from_camera(loc, angles, kin::Side::right).matrix())}};
}

json cmd_project(const Options& o) {
  const kin::HeadModel head = head_model(o);
  const kin::Loc loc = parse_loc("--loc", o.loc);
  const kin::HeadAngles angles = parse_head_angles("--head", o.head_angles);
  const kin::Vec3 point = parse_vec3("--point", o.point);
  json out;
  for (const auto& [side, name] : gazed::common::enum_table<kin::Side>()) {
    const kin::Pixel px =
        kin::project(head.geometry().camera, head.lab_from_camera(loc, angles, side), point);
    if (!px.in_front)
      throw UsageError(std::string("--point: behind the ") + name + " camera (no image)");
    out[std::string("pixel_") + name] = {px.xy.x(), px.xy.y()};
  }
  return out;
}

json cmd_triangulate(const Options& o) {
  const kin::HeadModel head = head_model(o);
  const kin::Loc loc = parse_loc("--loc", o.loc);
  const kin::HeadAngles angles = parse_head_angles("--head", o.head_angles);
  const kin::StereoView views[2] = {{head.lab_from_camera(loc, angles, kin::Side::left),
                                     parse_vec2("--pixel-left", o.pixel_left)},
                                    {head.lab_from_camera(loc, angles, kin::Side::right),
                                     parse_vec2("--pixel-right", o.pixel_right)}};
  const kin::CameraIntrinsics& cam = head.geometry().camera;
  const kin::StereoResult r = o.method == "midpoint"
                                  ? kin::triangulate_midpoint(cam, views[0], views[1])
                                  : kin::triangulate_pseudoinverse(cam, views);
  if (!r.ok())
    throw UsageError(std::string("--pixel-left/--pixel-right: cannot triangulate: ") +
                     kin::to_string(r.status));
  return {{"point_lab_mm", {r.point_lab.x(), r.point_lab.y(), r.point_lab.z()}},
          {"gap_mm", r.gap_mm}};
}

/// Every frame of kinematics/frames.md at one location (and head configuration).
json cmd_frames(const Options& o) {
  const kin::HeadModel head = head_model(o);
  const kin::Loc loc = parse_loc("--loc", o.loc);
  const kin::HeadAngles angles =
      o.head_angles.empty() ? kin::HeadAngles{} : parse_head_angles("--head", o.head_angles);
  json frames;
  frames["lab_from_t6"] = matrix_json(head.lab_from_t6(loc).matrix());
  frames["lab_from_tool"] = matrix_json(head.lab_from_tool(loc).matrix());
  frames["lab_from_joint6_flange"] = matrix_json(head.lab_from_joint6_flange(loc).matrix());
  frames["lab_from_flange"] = matrix_json(head.lab_from_flange(loc).matrix());
  frames["lab_from_eye_left"] = matrix_json(head.lab_from_eye(loc, kin::Side::left).matrix());
  frames["lab_from_eye_right"] = matrix_json(head.lab_from_eye(loc, kin::Side::right).matrix());
  frames["lab_from_camera_left"] =
      matrix_json(head.lab_from_camera(loc, angles, kin::Side::left).matrix());
  frames["lab_from_camera_right"] =
      matrix_json(head.lab_from_camera(loc, angles, kin::Side::right).matrix());
  json out{{"frames", frames}};
  if (!o.point.empty()) {
    const kin::Vec3 p = parse_vec3("--point", o.point);
    out["point_mm"] = {{"lab", vec_json(p)},
                       {"flange", vec_json(head.flange_point_from_lab(loc, p))},
                       {"eye_left", vec_json(head.eye_point_from_lab(loc, p, kin::Side::left))},
                       {"eye_right", vec_json(head.eye_point_from_lab(loc, p, kin::Side::right))}};
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"gazekin: the gazed kinematics library on the command line (JSON on stdout)"};
  app.require_subcommand(1);
  app.fallthrough();
  bool pretty = false;
  app.add_flag("--pretty", pretty, "indent the JSON output");
  Options o;
  json (*run)(const Options&) = nullptr;

  CLI::App* loc2mat =
      app.add_subcommand("loc2mat", "TOOL in LAB (4x4) from a VAL location (TR259 7)");
  add_loc(loc2mat, o);
  loc2mat->callback([&] { run = cmd_loc2mat; });

  CLI::App* mat2loc =
      app.add_subcommand("mat2loc", "VAL location from a rigid 4x4 TOOL-in-LAB matrix (TR259 9)");
  mat2loc->add_option("--matrix", o.matrix, "16 numbers m00,m01,...,m33, row-major")->required();
  mat2loc->add_option("--tolerance", o.tolerance, "rigidity tolerance (default 1e-6)")
      ->check(gazed::cli::positive());
  mat2loc->callback([&] { run = cmd_mat2loc; });

  // aim and jacobian take the same options: a location, a target, a geometry.
  const auto add_aim_command = [&](const char* name, const char* description,
                                   const char* beyond_ranges, json (*command)(const Options&)) {
    CLI::App* sub = app.add_subcommand(name, description);
    add_loc(sub, o);
    sub->add_option("--target", o.target, "LAB target x,y,z (mm)")->required();
    add_geometry(sub, o, "--head,--head-file");
    sub->add_flag("--allow-out-of-range", o.allow_out_of_range, beyond_ranges);
    sub->callback([&, command] {
      o.head_file_option = "--head";
      run = command;
    });
  };
  add_aim_command("aim", "head angles (deg) putting a LAB target on both optic axes",
                  "print angles outside the motor ranges", cmd_aim);
  add_aim_command("jacobian", "d(tilt, pan_left, pan_right)/d(x,y,z,o,a,t), rad/mm and rad/rad",
                  "print the Jacobian outside the motor ranges", cmd_jacobian);

  CLI::App* camera = app.add_subcommand("camera", "both camera frames in LAB (4x4)");
  add_loc(camera, o);
  camera->add_option("--head", o.head_angles, "head angles TILT,LEFT,RIGHT (deg)")->required();
  add_geometry(camera, o, "--head-file");
  camera->callback([&] { run = cmd_camera; });

  CLI::App* project =
      app.add_subcommand("project", "pixel coordinates of a LAB point in both cameras");
  add_loc(project, o);
  project->add_option("--head", o.head_angles, "head angles TILT,LEFT,RIGHT (deg)")->required();
  project->add_option("--point", o.point, "LAB point x,y,z (mm)")->required();
  add_geometry(project, o, "--head-file");
  project->callback([&] { run = cmd_project; });

  CLI::App* tri =
      app.add_subcommand("triangulate", "LAB point from a pixel in each camera (TR259 11-12)");
  add_loc(tri, o);
  tri->add_option("--head", o.head_angles, "head angles TILT,LEFT,RIGHT (deg)")->required();
  tri->add_option("--pixel-left", o.pixel_left, "left camera pixel x,y")->required();
  tri->add_option("--pixel-right", o.pixel_right, "right camera pixel x,y")->required();
  tri->add_option("--method", o.method, "pseudoinverse (TR259 11, default) or midpoint (TR259 12)")
      ->check(CLI::IsMember({"pseudoinverse", "midpoint"}));
  add_geometry(tri, o, "--head-file");
  tri->callback([&] { run = cmd_triangulate; });

  CLI::App* frames =
      app.add_subcommand("frames", "every frame of kinematics/frames.md in LAB (4x4)");
  add_loc(frames, o);
  frames->add_option("--head", o.head_angles, "head angles TILT,LEFT,RIGHT (deg), default 0,0,0");
  frames->add_option("--point", o.point, "also give this LAB point in FLANGE and both EYE frames");
  add_geometry(frames, o, "--head-file");
  frames->callback([&] { run = cmd_frames; });

  CLI::App* fk = app.add_subcommand(
      "fk", "VAL location of TOOL from joint angles J1..J6 (deg) with the configured arm (arm.*)");
  fk->add_option("--joints", o.joints, "joint angles J1,...,J6 (deg), as VAL's WHERE prints them")
      ->required();
  fk->add_option("--config", o.config_path,
                 "gazed configuration whose arm.* and head.tool are used (default: their "
                 "defaults: rochester-lab, nulltool)")
      ->check(gazed::cli::regular_file());
  fk->callback([&] { run = cmd_fk; });

  if (const int rc = gazed::cli::parse(app, argc, argv); rc >= 0) return rc;
  try {
    if (run == nullptr) throw UsageError("no subcommand");
    const json out = run(o);
    require_finite(out, "--loc/--target");
    std::cout << out.dump(pretty ? 2 : -1) << '\n';
    return 0;
  } catch (const UsageError& e) {
    std::cerr << "gazekin: " << e.what() << '\n';
    return kExitBadInput;
  }
}
