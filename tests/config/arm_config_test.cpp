// arm: the Puma DH table of VAL precision points from the configuration (config.hpp ArmConfig,
// docs/kinematics.md "Puma DH table"): the default model gives TR259 13.3's datum, a custom
// table written in YAML reproduces Corke's PUMA 560 (and its published pose), bad tables are
// refused at their line.

#include "gazed/config/load.hpp"
#include "gazed/kinematics/puma.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>
#include <string>

namespace gazed::config {
namespace {

using ::testing::HasSubstr;

Config load(const std::string& text) {
  const LoadResult r = parse_config(text, "arm.yaml");
  EXPECT_TRUE(r.ok()) << ::testing::PrintToString(r.messages());
  return r.ok() ? *r.config : defaults();
}

std::vector<std::string> errors_of(const std::string& text) {
  const LoadResult r = parse_config(text, "arm.yaml");
  EXPECT_FALSE(r.ok()) << text;
  return r.messages();
}

constexpr std::array<double, 6> kZero{};

TEST(ArmConfig, TheDefaultIsTheLabArmAndGivesTheTr259Datum) {
  const Config c = defaults();
  EXPECT_EQ(c.arm.model, ArmModel::rochester_lab);
  // TR259 13.3: at zero joint angles with NULLTOOL, VAL reports (650, 190.13, 975, 90, -90, 0).
  const auto v = c.arm.puma().loc_from_joints(kZero, kin::nulltool()).to_val();
  const std::array<double, 6> datum{650, 190.13, 975, 90, -90, 0};
  for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR(v[i], datum[i], 1e-9) << i;
}

TEST(ArmConfig, TheLabTableWrittenOutAsCustomGivesTheSameDatum) {
  // puma-dh.md's inferred table, with the DH end frame = NULLTOOL relative to T6: checks the
  // conventions of dh and t6 against the datum, not against the code's own table.
  const Config c = load(
      "arm:\n  model: custom\n  dh:\n    - [0, 0, -90, 0, 1]\n    - [0, 650, 0, 0, 1]\n"
      "    - [190.13, 0, 90, 0, 1]\n    - [850, 0, -90, 0, 1]\n    - [0, 0, 90, 0, 1]\n"
      "    - [125, 0, 0, 0, 1]\n  t6: [0, 0, 0, 90, -90, 0]\n");
  const auto v = c.arm.puma().loc_from_joints(kZero, kin::nulltool()).to_val();
  const std::array<double, 6> datum{650, 190.13, 975, 90, -90, 0};
  for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR(v[i], datum[i], 1e-9) << i;
}

const char* const kCorkeYaml =
    "arm:\n"
    "  model: custom\n"
    "  dh:                       # Corke's PUMA 560 (shared/reference/puma-dh.md), mm\n"
    "    - [0, 0, 90, 0, 1]\n"
    "    - [0, 431.8, 0, 0, 1]\n"
    "    - [150.05, 20.3, -90, 0, 1]\n"
    "    - [431.8, 0, 90, 0, 1]\n"
    "    - [0, 0, -90, 0, 1]\n"
    "    - [0, 0, 0, 0, 1]\n";

TEST(ArmConfig, ACustomTableEqualToCorkesReproducesPuma560) {
  const kin::PumaModel custom = load(kCorkeYaml).arm.puma();
  const kin::PumaModel corke = kin::PumaModel::corke_puma560();
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> q(-kin::kPi, kin::kPi);
  for (int n = 0; n < 200; ++n) {
    std::array<double, 6> j{};
    for (double& x : j) x = q(rng);
    const kin::Transform a = custom.lab_from_t6(j), b = corke.lab_from_t6(j);
    EXPECT_LT((a.matrix() - b.matrix()).cwiseAbs().maxCoeff(), 1e-9) << n;
  }
  // The published pose at qn = (0, 45, 180, 0, 45, 0) deg: (0.596303, -0.15005, -0.014354) m,
  // rotation rows (0,0,1), (0,1,0), (-1,0,0).
  const double d = kin::kPi / 180;
  const kin::Transform t = custom.lab_from_t6({0, 45 * d, 180 * d, 0, 45 * d, 0});
  EXPECT_NEAR(t.translation().x(), 596.303, 1e-3);
  EXPECT_NEAR(t.translation().y(), -150.05, 1e-3);
  EXPECT_NEAR(t.translation().z(), -14.354, 1e-3);
  kin::Mat3 r;
  r << 0, 0, 1, 0, 1, 0, -1, 0, 0;
  EXPECT_LT((t.linear() - r).cwiseAbs().maxCoeff(), 1e-9);
  // And puma560 by name is the same table.
  const kin::PumaModel named = load("arm: {model: puma560}\n").arm.puma();
  EXPECT_LT((named.lab_from_t6({0, 45 * d, 180 * d, 0, 45 * d, 0}).matrix() - t.matrix()).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(ArmConfig, BaseAndT6OverrideTheModelsFrames) {
  // Base: the arm stands 500 mm up and turned 90 deg about LAB z (a relative location's T is
  // the last Rot_z). Its DH origin is then at LAB (0, 0, 500) and DH x is LAB y.
  const Config c = load("arm: {model: puma560, base: [0, 0, 500, 0, 0, 90]}\n");
  const kin::Transform t = c.arm.puma().lab_from_t6(kZero);
  // Corke at q = 0: (452.1, -150.05, 431.8) mm in the DH base.
  EXPECT_NEAR(t.translation().x(), 150.05, 1e-9);
  EXPECT_NEAR(t.translation().y(), 452.1, 1e-9);
  EXPECT_NEAR(t.translation().z(), 931.8, 1e-9);
}

TEST(ArmConfig, ABadTableIsRefusedAtItsLine) {
  const std::string head = "arm:\n  model: custom\n  dh:\n";
  const std::string good = "    - [0, 0, 0, 0, 1]\n";
  // NaN in row 2 (file line 5).
  auto e = errors_of(head + good + "    - [0, .nan, 0, 0, 1]\n" + good + good + good + good);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_THAT(e[0], HasSubstr("arm.yaml:5:"));
  EXPECT_THAT(e[0], HasSubstr("arm.dh: joint 2 a_mm: '.nan' is not a finite number"));
  // Five rows.
  e = errors_of(head + good + good + good + good + good);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_THAT(e[0], HasSubstr("arm.yaml:4:"));
  EXPECT_THAT(e[0], HasSubstr("expected 6 rows [d_mm, a_mm, alpha_deg, offset_deg, sign], one per joint, got 5 rows"));
  // Sign 2 in row 6 (line 9).
  e = errors_of(head + good + good + good + good + good + "    - [0, 0, 0, 0, 2]\n");
  ASSERT_EQ(e.size(), 1u);
  EXPECT_THAT(e[0], HasSubstr("arm.yaml:9:"));
  EXPECT_THAT(e[0], HasSubstr("joint 6 sign: 2 must be 1 or -1"));
  // A row of four numbers (line 6), an angle out of range (line 7).
  e = errors_of(head + good + good + "    - [0, 0, 0, 1]\n" + "    - [0, 0, 400, 0, 1]\n" + good + good);
  ASSERT_EQ(e.size(), 2u);
  EXPECT_THAT(e[0], HasSubstr("arm.yaml:6:"));
  EXPECT_THAT(e[0], HasSubstr("for joint 3, got 4 numbers"));
  EXPECT_THAT(e[1], HasSubstr("arm.yaml:7:"));
  EXPECT_THAT(e[1], HasSubstr("joint 4 alpha_deg: 400 is above the maximum 360"));
}

TEST(ArmConfig, TheTableGoesWithTheCustomModelOnly) {
  auto e = errors_of("arm:\n  model: custom\n");
  ASSERT_EQ(e.size(), 1u);
  EXPECT_THAT(e[0], HasSubstr("arm.yaml:2:"));
  EXPECT_THAT(e[0], HasSubstr("arm.model custom needs arm.dh"));
  e = errors_of("arm:\n  model: puma560\n  dh: [[0, 0, 0, 0, 1], [0, 0, 0, 0, 1], [0, 0, 0, 0, 1], "
                "[0, 0, 0, 0, 1], [0, 0, 0, 0, 1], [0, 0, 0, 0, 1]]\n");
  ASSERT_EQ(e.size(), 1u);
  EXPECT_THAT(e[0], HasSubstr("arm.yaml:3:"));
  EXPECT_THAT(e[0], HasSubstr("arm.dh is only read with arm.model custom; puma560 has its own table"));
  e = errors_of("arm: {model: puma561}\n");
  ASSERT_EQ(e.size(), 1u);
  EXPECT_THAT(e[0], HasSubstr("did you mean puma560?"));
  e = errors_of("arm: {base: [0, 0, 0, 0, 0]}\n");
  ASSERT_EQ(e.size(), 1u);
  EXPECT_THAT(e[0], HasSubstr("arm.base: expected ~ or 6 numbers [X, Y, Z, O, A, T], got 5 numbers"));
}

}  // namespace
}  // namespace gazed::config
