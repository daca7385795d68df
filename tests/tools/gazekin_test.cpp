// gazekin, the program: runs the built binary and checks its JSON, its exit status and its
// messages. Expected values come from hand calculations with the ERRATA.md conventions, from
// the tool's own outputs combined in a way that must close (project after aim gives the image
// centre, mat2loc undoes loc2mat), or from central differences of `gazekin aim` — never from
// numbers the tool printed.
#include "run_program.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace {

using nlohmann::json;
using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr double kDeg = std::numbers::pi / 180.0;

struct CliResult {
  int status = -1;
  std::string out, err;
  json parsed() const { return json::parse(out); }
};

CliResult gazekin(const std::vector<std::string>& args) {
  const gazed::test::ProgramRun run = gazed::test::run_program(GAZEKIN_PATH, args);
  CliResult r;
  r.status = run.status;
  r.out = run.out;
  r.err = run.err;
  return r;
}

CliResult ok(const std::vector<std::string>& args) {
  CliResult r = gazekin(args);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  return r;
}

std::string csv(const std::vector<double>& v) {
  std::ostringstream o;
  o.precision(17);
  for (std::size_t i = 0; i < v.size(); ++i) o << (i ? "," : "") << v[i];
  return o.str();
}

// Hand-written elementary rotations (right-handed, TR259 2), row-major 3x3.
using M3 = std::array<std::array<double, 3>, 3>;
M3 mul(const M3& a, const M3& b) {
  M3 c{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) c[i][j] += a[i][k] * b[k][j];
  return c;
}
M3 rx(double a) {
  return {{{1, 0, 0}, {0, std::cos(a), -std::sin(a)}, {0, std::sin(a), std::cos(a)}}};
}
M3 ry(double a) {
  return {{{std::cos(a), 0, std::sin(a)}, {0, 1, 0}, {-std::sin(a), 0, std::cos(a)}}};
}
M3 rz(double a) {
  return {{{std::cos(a), -std::sin(a), 0}, {std::sin(a), std::cos(a), 0}, {0, 0, 1}}};
}

void expect_matrix(const json& m, const M3& r, const std::array<double, 3>& p, double tol) {
  ASSERT_EQ(m.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    ASSERT_EQ(m[i].size(), 4u);
    for (int j = 0; j < 4; ++j) {
      const double expected = i == 3 ? (j == 3 ? 1.0 : 0.0) : j == 3 ? p[i] : r[i][j];
      EXPECT_NEAR(m[i][j].get<double>(), expected, tol) << "element (" << i << "," << j << ")";
    }
  }
}

// ---- loc2mat / mat2loc (TR259 7 and 9, ERRATA 1-3) ----

TEST(GazekinLoc2Mat, ZeroLocIsRotZMinus90RotY90) {
  // Rot_z(-90) Rot_y(90) by hand: rows (0,1,0), (0,0,-1), (-1,0,0); T6 at zero joints.
  const json j = ok({"loc2mat", "--loc", "0,0,0,0,0,0"}).parsed();
  ASSERT_TRUE(j.contains("matrix"));
  expect_matrix(j["matrix"], M3{{{0, 1, 0}, {0, 0, -1}, {-1, 0, 0}}}, {0, 0, 0}, 1e-15);
}

TEST(GazekinLoc2Mat, GeneralLocIsTheErrataChain) {
  const double o = 23, a = -71, t = 140;
  const M3 r =
      mul(mul(mul(mul(rz(-90 * kDeg), ry(90 * kDeg)), rx(-o * kDeg)), ry(a * kDeg)), rz(t * kDeg));
  const json j = ok({"loc2mat", "--loc", csv({1300, -98, 780, o, a, t})}).parsed();
  expect_matrix(j["matrix"], r, {1300, -98, 780}, 1e-12);
}

TEST(GazekinMat2Loc, InvertsLoc2Mat) {
  const std::vector<double> loc{-250.5, 900, 1200.25, 37.5, -61, -120};
  const json m = ok({"loc2mat", "--loc", csv(loc)}).parsed()["matrix"];
  std::vector<double> flat;
  for (const auto& row : m)
    for (const auto& x : row) flat.push_back(x.get<double>());
  const json j = ok({"mat2loc", "--matrix", csv(flat)}).parsed();
  ASSERT_TRUE(j.contains("loc"));
  ASSERT_EQ(j["loc"].size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR(j["loc"][i].get<double>(), loc[i], 1e-9) << i;
}

TEST(GazekinMat2Loc, AtAMinus90OnlyOPlusTIsDefinedAndTIsZero) {
  // ERRATA 3: at A = -90 the rotation depends on O + T alone; loc.hpp's canonical T = 0.
  const json m = ok({"loc2mat", "--loc", "100,200,300,30,-90,20"}).parsed()["matrix"];
  std::vector<double> flat;
  for (const auto& row : m)
    for (const auto& x : row) flat.push_back(x.get<double>());
  const json j = ok({"mat2loc", "--matrix", csv(flat)}).parsed();
  const std::vector<double> expected{100, 200, 300, 50, -90, 0};
  for (std::size_t i = 0; i < 6; ++i)
    EXPECT_NEAR(j["loc"][i].get<double>(), expected[i], 1e-9) << i;
}

TEST(GazekinMat2Loc, IdentityIsNulltoolAtTheOrigin) {
  // TR259 3.2: NULLTOOL = (0,0,0,90,-90,0) makes TOOL parallel to LAB.
  const json j = ok({"mat2loc", "--matrix", "1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1"}).parsed();
  const std::vector<double> expected{0, 0, 0, 90, -90, 0};
  for (std::size_t i = 0; i < 6; ++i)
    EXPECT_NEAR(j["loc"][i].get<double>(), expected[i], 1e-12) << i;
}

// ---- aim / jacobian (TR394 3.4, ERRATA 4-6) ----
//
// At O = 0, A = -90, T = 0 the TOOL rotation is Rot_z(-90); JOINT_6_FLANGE = TOOL Rot_x(-90) has
// axes x = LAB -Y, y = LAB -Z, z = LAB +X (by hand). With the tr394 set the left EYE origin is
// p + (LEFT + TOOL_X) x + TOOL_Y y = p + (0, 21.22, 149.2). A target at EYE (0, ALT, D) is
// straight ahead of the left camera: tilt 0, pan_left 0, pan_right = atan2(-(RIGHT-LEFT), D).

const std::vector<double> kP{1000, 0, 800};
const std::string kLoc = "1000,0,800,0,-90,0";
constexpr double kD = 1500;

TEST(GazekinAim, StraightAheadOfTheLeftCamera) {
  const std::string target = csv({kP[0] + kD, kP[1] + 21.22, kP[2] + 149.2 + 65.1});
  const CliResult r = ok({"aim", "--loc", kLoc, "--target", target});
  const json j = r.parsed();
  ASSERT_EQ(j.size(), 3u) << r.out;
  EXPECT_NEAR(j["tilt_deg"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(j["pan_left_deg"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(j["pan_right_deg"].get<double>(), std::atan2(-170.44, kD) / kDeg, 1e-9);
}

TEST(GazekinAim, Tr259ProfileAndHeadFileAgree) {
  // tr259: LEFT + TOOL_X = -12.7, so the left EYE origin is p + (0, 12.7, 149.2); baseline 165.1.
  const std::string target = csv({kP[0] + kD, kP[1] + 12.7, kP[2] + 149.2 + 65.1});
  const json j = ok({"aim", "--loc", kLoc, "--target", target, "--profile", "tr259"}).parsed();
  EXPECT_NEAR(j["tilt_deg"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(j["pan_left_deg"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(j["pan_right_deg"].get<double>(), std::atan2(-165.1, kD) / kDeg, 1e-9);

  char name[] = "/tmp/gazekin_test_headXXXXXX";
  const int fd = mkstemp(name);
  ASSERT_GE(fd, 0);
  close(fd);
  std::ofstream(name) << "base: tr259\n";
  for (const char* option : {"--head", "--profile"}) {
    const json f = ok({"aim", "--loc", kLoc, "--target", target, option, name}).parsed();
    EXPECT_NEAR(f["pan_right_deg"].get<double>(), std::atan2(-165.1, kD) / kDeg, 1e-9) << option;
  }
  std::ofstream(name) << "base: tr259\nbogus_key: 1\n";
  const CliResult bad = gazekin({"aim", "--loc", kLoc, "--target", target, "--head", name});
  EXPECT_EQ(bad.status, 2);
  EXPECT_EQ(bad.out, "");
  EXPECT_THAT(bad.err,
              HasSubstr(std::string("gazekin: --head: ") + name + ":2: bogus_key: unknown key"));
  std::remove(name);
}

TEST(GazekinAim, TranslationExperimentHasZeroTilt) {
  // TR394 8: the target sits on the line y_e = ALT_OFFSET, so the tilt is exactly 0.
  const json j =
      ok({"aim", "--loc", "1300,0,1000,-6.4,-90,0", "--target", "11300,-82.55,1214.3"}).parsed();
  EXPECT_NEAR(j["tilt_deg"].get<double>(), 0.0, 1e-9);
}

TEST(GazekinJacobian, ShapeAndCentralDifferencesOfAim) {
  const std::vector<double> loc{1300, -98, 780, -6.4, -90, 0};
  const std::string target = "2140,-170,805";
  const json j = ok({"jacobian", "--loc", csv(loc), "--target", target}).parsed();
  EXPECT_EQ(j["rows"], json({"tilt", "pan_left", "pan_right"}));
  EXPECT_EQ(j["cols"], json({"x", "y", "z", "o", "a", "t"}));
  ASSERT_EQ(j["J"].size(), 3u);
  const char* keys[3] = {"tilt_deg", "pan_left_deg", "pan_right_deg"};
  for (std::size_t c = 0; c < 6; ++c) {
    // Steps: 0.01 mm, 0.001 deg; the Jacobian's angle columns are per radian.
    const double h = c < 3 ? 0.01 : 0.001;
    std::vector<double> plus = loc, minus = loc;
    plus[c] += h;
    minus[c] -= h;
    const json jp = ok({"aim", "--loc", csv(plus), "--target", target}).parsed();
    const json jm = ok({"aim", "--loc", csv(minus), "--target", target}).parsed();
    const double step = c < 3 ? 2 * h : 2 * h * kDeg;
    for (std::size_t r = 0; r < 3; ++r) {
      const double fd = (jp[keys[r]].get<double>() - jm[keys[r]].get<double>()) * kDeg / step;
      const double scale = c < 3 ? 1e-3 : 1.0;  // rad/mm entries are ~1e-3, rad/rad ~1
      EXPECT_NEAR(j["J"][r][c].get<double>(), fd, 1e-6 * scale) << "row " << r << " col " << c;
    }
  }
}

// ---- camera / project / triangulate (TR259 4, 6, 11, 12) ----
//
// Head (0,0,0) at kLoc: CAM = EYE Trans(0,ALT,0) Trans(0,0,AZ), rotation = JOINT_6_FLANGE's
// (columns (0,-1,0), (0,0,-1), (1,0,0)), origin p + (AZ, 21.22, 149.2 - ALT) for the left
// camera and 170.44 mm further along LAB -Y for the right.

TEST(GazekinCamera, UntiltedCamerasByHand) {
  const json j = ok({"camera", "--loc", kLoc, "--head", "0,0,0"}).parsed();
  const M3 r{{{0, 0, 1}, {-1, 0, 0}, {0, -1, 0}}};
  expect_matrix(j["camera_left"], r, {kP[0] + 34.9, kP[1] + 21.22, kP[2] + 214.3}, 1e-9);
  expect_matrix(j["camera_right"], r, {kP[0] + 34.9, kP[1] + 21.22 - 170.44, kP[2] + 214.3}, 1e-9);
}

TEST(GazekinCamera, TiltAndPanMoveTheOpticAxis) {
  // Pan left by +10 deg (Rot_y about the camera's y = LAB -Z): the optic axis (1,0,0) turns to
  // (cos 10, -sin 10, 0) in LAB; the right camera (pan 0) keeps (1,0,0).
  const json j = ok({"camera", "--loc", kLoc, "--head", "0,10,0"}).parsed();
  EXPECT_NEAR(j["camera_left"][0][2].get<double>(), std::cos(10 * kDeg), 1e-12);
  EXPECT_NEAR(j["camera_left"][1][2].get<double>(), -std::sin(10 * kDeg), 1e-12);
  EXPECT_NEAR(j["camera_right"][0][2].get<double>(), 1.0, 1e-12);
}

TEST(GazekinProject, PointsInFrontOfUntiltedCameras) {
  // A point 2000 mm along the left optic axis and 100 mm to its right (camera x = LAB -Y):
  // left pixel x = 255 + f 100 / 2000; in the right camera it is 70.44 mm to the left.
  const std::vector<double> point{kP[0] + 34.9 + 2000, kP[1] + 21.22 - 100, kP[2] + 214.3};
  const json j = ok({"project", "--loc", kLoc, "--head", "0,0,0", "--point", csv(point)}).parsed();
  ASSERT_EQ(j["pixel_left"].size(), 2u);
  EXPECT_NEAR(j["pixel_left"][0].get<double>(), 255 + 980.5 * 100 / 2000, 1e-9);
  EXPECT_NEAR(j["pixel_left"][1].get<double>(), 255, 1e-9);
  EXPECT_NEAR(j["pixel_right"][0].get<double>(), 255 - 980.5 * 70.44 / 2000, 1e-9);
  EXPECT_NEAR(j["pixel_right"][1].get<double>(), 255, 1e-9);
}

TEST(GazekinProject, AimedTargetIsAtTheImageCentre) {
  const std::string loc = "1300,-98,780,-6.4,-90,0", target = "2140,-170,805";
  const json a = ok({"aim", "--loc", loc, "--target", target}).parsed();
  const std::string head = csv({a["tilt_deg"].get<double>(), a["pan_left_deg"].get<double>(),
                                a["pan_right_deg"].get<double>()});
  const json p = ok({"project", "--loc", loc, "--head", head, "--point", target}).parsed();
  for (const char* k : {"pixel_left", "pixel_right"})
    for (int i = 0; i < 2; ++i) EXPECT_NEAR(p[k][i].get<double>(), 255.0, 1e-6) << k;
}

TEST(GazekinTriangulate, RecoversTheProjectedPointBothMethods) {
  const std::vector<double> point{kP[0] + 34.9 + 2000, kP[1] + 21.22 - 100, kP[2] + 214.3 + 40};
  const json p = ok({"project", "--loc", kLoc, "--head", "0,0,0", "--point", csv(point)}).parsed();
  const std::string pl = csv({p["pixel_left"][0].get<double>(), p["pixel_left"][1].get<double>()});
  const std::string pr =
      csv({p["pixel_right"][0].get<double>(), p["pixel_right"][1].get<double>()});
  for (const char* method : {"pseudoinverse", "midpoint"}) {
    const json t = ok({"triangulate", "--loc", kLoc, "--head", "0,0,0", "--pixel-left", pl,
                       "--pixel-right", pr, "--method", method})
                       .parsed();
    ASSERT_EQ(t["point_lab_mm"].size(), 3u);
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(t["point_lab_mm"][i].get<double>(), point[static_cast<std::size_t>(i)], 1e-6)
          << method;
    EXPECT_LT(t["gap_mm"].get<double>(), 1e-6) << method;
  }
  // One pixel of vertical disagreement opens a gap between the rays.
  const std::string pr_off =
      csv({p["pixel_right"][0].get<double>(), p["pixel_right"][1].get<double>() + 1});
  const json t = ok({"triangulate", "--loc", kLoc, "--head", "0,0,0", "--pixel-left", pl,
                     "--pixel-right", pr_off})
                     .parsed();
  EXPECT_GT(t["gap_mm"].get<double>(), 0.5);
}

TEST(GazekinFrames, EveryFrameNamedInFramesMd) {
  const json j = ok({"frames", "--loc", kLoc, "--point", "2500,0,1000"}).parsed();
  for (const char* f :
       {"lab_from_t6", "lab_from_tool", "lab_from_joint6_flange", "lab_from_flange",
        "lab_from_eye_left", "lab_from_eye_right", "lab_from_camera_left", "lab_from_camera_right"})
    EXPECT_TRUE(j["frames"].contains(f)) << f;
  // JOINT_6_FLANGE by hand (see above); FLANGE = JOINT_6_FLANGE Trans(64, -149.2, 0).
  const M3 r{{{0, 0, 1}, {-1, 0, 0}, {0, -1, 0}}};
  expect_matrix(j["frames"]["lab_from_joint6_flange"], r, {kP[0], kP[1], kP[2]}, 1e-9);
  expect_matrix(j["frames"]["lab_from_flange"], r, {kP[0], kP[1] - 64, kP[2] + 149.2}, 1e-9);
  // The point in FLANGE: (x, y, z)_flange = (-(Y - Y_f), -(Z - Z_f), X - X_f).
  const json f = j["point_mm"]["flange"];
  EXPECT_NEAR(f[0].get<double>(), -(0 - (kP[1] - 64)), 1e-9);
  EXPECT_NEAR(f[1].get<double>(), -(1000 - (kP[2] + 149.2)), 1e-9);
  EXPECT_NEAR(f[2].get<double>(), 2500 - kP[0], 1e-9);
}

// ---- bad input: one line on stderr naming the argument, nothing on stdout, exit 2 ----

struct BadCase {
  std::vector<std::string> args;
  std::string message;
};

void PrintTo(const BadCase& c, std::ostream* os) {
  *os << "gazekin";
  for (const std::string& a : c.args) *os << " " << a;
}

class GazekinBadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(GazekinBadInput, ExitTwoNothingOnStdoutOneLineOnStderr) {
  const CliResult r = gazekin(GetParam().args);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_THAT(r.err, StartsWith("gazekin: "));
  EXPECT_THAT(r.err, HasSubstr(GetParam().message));
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "more than one line: " << r.err;
}

const std::string kExpLoc = "1300,-98,780,-6.4,-90,0";

/// "3_aim_target_number_2_of_3_abc_is_not_a_number": the case's index, its subcommand and the
/// words of the message it expects (names hold letters, digits and '_' only).
std::string bad_case_name(const ::testing::TestParamInfo<BadCase>& info) {
  std::string words = info.param.message;
  if (words.rfind("gazekin: ", 0) == 0) words.erase(0, 9);
  std::string n = std::to_string(info.index) + "_" +
                  (info.param.args.empty() ? std::string("none") : info.param.args[0]) + "_";
  for (char c : words) {
    const bool keep = std::isalnum(static_cast<unsigned char>(c)) != 0;
    if (keep)
      n += c;
    else if (n.back() != '_')
      n += '_';
  }
  while (n.back() == '_') n.pop_back();
  for (char& c : n)
    if (c == '-') c = '_';
  return n;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, GazekinBadInput,
    ::testing::Values(
        BadCase{{"aim", "--loc", kExpLoc, "--target", "2140,-170"},
                "gazekin: --target: expected 3 numbers, got 2"},
        BadCase{{"aim", "--loc", kExpLoc, "--target", "2140,-170,805,1"},
                "--target: expected 3 numbers, got 4"},
        BadCase{{"aim", "--loc", "1300,-98,780,-6.4,-90", "--target", "2140,-170,805"},
                "--loc: expected 6 numbers, got 5"},
        BadCase{{"aim", "--loc", kExpLoc, "--target", "2140,abc,805"},
                "--target: number 2 of 3 ('abc') is not a number"},
        BadCase{{"aim", "--loc", kExpLoc, "--target", "2140,1.5.2,805"},
                "--target: number 2 of 3 ('1.5.2') is not a number"},
        BadCase{{"aim", "--loc", kExpLoc, "--target", "2140,,805"},
                "--target: number 2 of 3 is empty"},
        BadCase{{"aim", "--loc", kExpLoc, "--target", "nan,0,805"},
                "--target: number 1 of 3 ('nan') is not finite"},
        BadCase{{"aim", "--loc", "1300,-98,780,inf,-90,0", "--target", "2140,-170,805"},
                "--loc: number 4 of 6 ('inf') is not finite"},
        BadCase{{"aim", "--loc", kExpLoc, "--target", "1e999,0,0"},
                "--target: number 1 of 3 ('1e999') is out of the range"},
        BadCase{{"aim", "--loc", kExpLoc, "--target", "0,-98,780"},
                "--target: unreachable: behind the head"},
        BadCase{{"aim", "--loc", kExpLoc, "--target", "1310,-98,929.2"},
                "--target: unreachable: within |ALT_OFFSET| = 65.1 mm of the tilt axis"},
        BadCase{{"aim", "--loc", kExpLoc, "--target", "1500,-2000,805"}, "--target: pans"},
        BadCase{{"aim", "--loc", kExpLoc, "--target", "1400,-98,2500"}, "--target: tilt"},
        BadCase{{"aim", "--loc", kExpLoc, "--target", "2140,-170,805", "--profile", "tr999"},
                "--profile: 'tr999' is neither a head profile"},
        BadCase{{"aim", "--loc", kExpLoc, "--target", "2140,-170,805", "--head",
                 "/nonexistent/head.yaml"},
                "--head: /nonexistent/head.yaml: cannot read the file"},
        BadCase{{"aim", "--loc", kExpLoc, "--target", "2140,-170,805", "--tool", "0,0,0"},
                "--tool: expected 6 numbers, got 3"},
        BadCase{{"aim", "--target", "2140,-170,805"}, "--loc is required"},
        BadCase{{"jacobian", "--loc", kExpLoc, "--target", "2140,-170"},
                "--target: expected 3 numbers, got 2"},
        BadCase{{"jacobian", "--loc", kExpLoc, "--target", "0,-98,780"}, "--target: unreachable"},
        BadCase{{"loc2mat", "--loc", "1,2,3"}, "--loc: expected 6 numbers, got 3"},
        BadCase{{"mat2loc", "--matrix", "1,0,0,0,0,1,0,0,0,0,1,0,0,0,0"},
                "--matrix: expected 16 numbers, got 15"},
        BadCase{{"mat2loc", "--matrix", "2,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1"},
                "--matrix: not a rigid transform: the rotation part is not orthonormal"},
        BadCase{{"mat2loc", "--matrix", "-1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1"},
                "--matrix: not a rigid transform: the rotation part is a reflection"},
        BadCase{{"mat2loc", "--matrix", "1,0,0,0,0,1,0,0,0,0,1,0,0,0,1,1"},
                "--matrix: not a rigid transform: the last row must be 0,0,0,1"},
        BadCase{{"camera", "--loc", kExpLoc, "--head", "0,0"}, "--head: expected 3 numbers, got 2"},
        BadCase{
            {"camera", "--loc", kExpLoc, "--head", "0,0,0", "--head-file", "/nonexistent/h.yaml"},
            "--head-file: /nonexistent/h.yaml: cannot read the file"},
        BadCase{{"project", "--loc", kExpLoc, "--head", "0,0,0", "--point", "0,-98,780"},
                "--point: behind the left camera"},
        BadCase{{"triangulate", "--loc", kExpLoc, "--head", "0,0,0", "--pixel-left", "255",
                 "--pixel-right", "255,255"},
                "--pixel-left: expected 2 numbers, got 1"},
        BadCase{{"triangulate", "--loc", kExpLoc, "--head", "0,0,0", "--pixel-left", "255,255",
                 "--pixel-right", "255,255", "--method", "midpoint"},
                "cannot triangulate: rays parallel"},
        BadCase{{"triangulate", "--loc", kExpLoc, "--head", "0,0,0", "--pixel-left", "255,255",
                 "--pixel-right", "255,255", "--method", "svd"},
                "--method"},
        BadCase{{"bogus-subcommand"}, "unknown subcommand 'bogus-subcommand'"},
        BadCase{{}, "a subcommand is required"}),
    bad_case_name);

// --- fk: VAL's location of a precision point (issue 13) -------------------------------------

TEST(GazekinFk, ZeroJointsGiveTheLabsDatumWithTheDefaultTable) {
  // TR259 13.3, Figure 1: all joints 0, TOOL = NULLTOOL: Loc (650, 190.13, 975, 90, -90, 0).
  const json j = ok({"fk", "--joints", "0,0,0,0,0,0"}).parsed();
  EXPECT_EQ(j.at("arm_model"), "rochester-lab");
  const std::array<double, 6> datum{650, 190.13, 975, 90, -90, 0};
  for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR(j.at("loc")[i].get<double>(), datum[i], 1e-9);
}

TEST(GazekinFk, ThePuma560TableGivesCorkesPublishedPosition) {
  // shared/reference/puma-dh.md: Corke's PUMA 560 at qn = (0, 45, 180, 0, 45, 0) deg puts T6 at
  // (0.596303, -0.15005, -0.014354) m; with NULLTOOL (no offset) TOOL is there too.
  const std::string dir = ::testing::TempDir();
  const std::string cfg = dir + "/gazekin-fk-puma560.yaml";
  {
    std::ofstream f(cfg);
    f << "arm:\n  model: puma560\n";
  }
  const json j = ok({"fk", "--joints", "0,45,180,0,45,0", "--config", cfg}).parsed();
  EXPECT_EQ(j.at("arm_model"), "puma560");
  EXPECT_NEAR(j.at("loc")[0].get<double>(), 596.303, 1e-3);
  EXPECT_NEAR(j.at("loc")[1].get<double>(), -150.05, 1e-3);
  EXPECT_NEAR(j.at("loc")[2].get<double>(), -14.354, 1e-3);
}

TEST(GazekinFk, BadJointsAndConfigsAreNamed) {
  CliResult r = gazekin({"fk", "--joints", "0,0,0,0,0"});
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("--joints: expected 6 numbers, got 5"));
  r = gazekin({"fk", "--joints", "0,0,x,0,0,0"});
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("--joints"));
  const std::string cfg = ::testing::TempDir() + "/gazekin-fk-bad.yaml";
  {
    std::ofstream f(cfg);
    f << "arm:\n  model: puma9000\n";
  }
  r = gazekin({"fk", "--joints", "0,0,0,0,0,0", "--config", cfg});
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("arm.model"));
  EXPECT_EQ(r.out, "");
}

}  // namespace
