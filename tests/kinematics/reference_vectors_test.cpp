// shared/reference/kinematics-vectors.json, produced by an independent implementation of the
// ERRATA.md conventions, reproduced to 1e-9.
#include "gazed/kinematics/camera.hpp"
#include "gazed/kinematics/head.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>

namespace gazed::kin {
namespace {

nlohmann::json load_reference() {
  std::ifstream in(GAZED_SHARED_DIR "/reference/kinematics-vectors.json");
  EXPECT_TRUE(in.good()) << "cannot open " GAZED_SHARED_DIR "/reference/kinematics-vectors.json";
  return nlohmann::json::parse(in);
}

Loc loc_of(const nlohmann::json& v) { return Loc::from_val(v[0], v[1], v[2], v[3], v[4], v[5]); }
Vec3 vec3_of(const nlohmann::json& v) { return Vec3(v[0], v[1], v[2]); }

HeadGeometry geometry_of(const nlohmann::json& c) {
  HeadGeometry g;
  g.alt_offset = c["alt"];
  g.left_offset = c["left"];
  g.right_offset = c["right"];
  g.tool_x_offset = c["tool_x"];
  g.tool_y_offset = c["tool_y"];
  g.tool_z_offset = c["tool_z"];
  g.az_offset = c["az"];
  return g;
}

constexpr double kTol = 1e-9;

TEST(ReferenceVectors, ConstantSetIsTheTr394Profile) {
  const auto ref = load_reference();
  const HeadGeometry from_json = geometry_of(ref["meta"]["constant_set"]);
  const HeadGeometry tr394 = *head_profile("tr394");
  EXPECT_EQ(from_json.alt_offset, tr394.alt_offset);
  EXPECT_EQ(from_json.left_offset, tr394.left_offset);
  EXPECT_EQ(from_json.right_offset, tr394.right_offset);
  EXPECT_EQ(from_json.tool_x_offset, tr394.tool_x_offset);
  EXPECT_EQ(from_json.tool_y_offset, tr394.tool_y_offset);
  EXPECT_EQ(from_json.tool_z_offset, tr394.tool_z_offset);
  EXPECT_EQ(from_json.az_offset, tr394.az_offset);
}

TEST(ReferenceVectors, ToolTransformAimJacobianAndEyeCoordinates) {
  const auto ref = load_reference();
  const HeadModel head(geometry_of(ref["meta"]["constant_set"]));
  ASSERT_FALSE(ref["vectors"].empty());
  for (const auto& v : ref["vectors"]) {
    SCOPED_TRACE("vector " + std::to_string(v["id"].get<int>()));
    const Loc loc = loc_of(v["loc"]);
    const Vec3 target = vec3_of(v["target_lab"]);

    const Eigen::Matrix4d tool = lab_from_tool(loc).matrix();
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c)
        EXPECT_NEAR(tool(r, c), v["tool_transform"][r][c].get<double>(), kTol);

    const auto back = loc_from_lab_from_tool(lab_from_tool(loc)).to_val();
    for (int i = 0; i < 6; ++i)
      EXPECT_NEAR(back[i], v["loc_from_tool_transform"][i].get<double>(), kTol);

    EXPECT_LT((head.eye_point_from_lab(loc, target, Side::left) - vec3_of(v["eye_L"])).norm(),
              kTol);
    EXPECT_LT((head.eye_point_from_lab(loc, target, Side::right) - vec3_of(v["eye_R"])).norm(),
              kTol);

    const AimWithJacobian aj = head.aim_and_jacobian(loc, target);
    ASSERT_TRUE(aj.aim.ok()) << to_string(aj.aim.status);
    EXPECT_NEAR(aj.aim.angles.tilt, v["head_rad"][0].get<double>(), kTol);
    EXPECT_NEAR(aj.aim.angles.pan_left, v["head_rad"][1].get<double>(), kTol);
    EXPECT_NEAR(aj.aim.angles.pan_right, v["head_rad"][2].get<double>(), kTol);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 6; ++c)
        EXPECT_NEAR(aj.jacobian(r, c), v["jacobian_rad"][r][c].get<double>(), kTol);

    const AimResult plain = head.aim(loc, target);
    EXPECT_EQ(plain.angles.tilt, aj.aim.angles.tilt);
    EXPECT_EQ(plain.angles.pan_left, aj.aim.angles.pan_left);
  }
}

}  // namespace
}  // namespace gazed::kin
