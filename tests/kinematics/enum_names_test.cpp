// The names of kinematics/' enums: the words gazekin and the daemon print for a failed aim or
// triangulation (docs/kinematics.md), and the sides of gazekin's JSON keys.
#include "../common/expect_enum_names.hpp"
#include "gazed/kinematics/camera.hpp"
#include "gazed/kinematics/head.hpp"

#include <gtest/gtest.h>

namespace gazed::kin {
namespace {

using testing::expect_enum_names;

TEST(EnumNames, AimStatus) {
  expect_enum_names<AimStatus>([](AimStatus s) -> const char* {
    switch (s) {
      case AimStatus::ok: return "ok";
      case AimStatus::non_finite_input: return "non-finite input";
      case AimStatus::inside_tilt_circle: return "target inside the tilt offset circle";
      case AimStatus::behind_head: return "target behind the head";
      case AimStatus::tilt_out_of_range: return "tilt out of range";
      case AimStatus::pan_out_of_range: return "pan out of range";
    }
    return nullptr;
  });
  EXPECT_STREQ(to_string(AimStatus::behind_head), "target behind the head");
  EXPECT_STREQ(to_string(static_cast<AimStatus>(99)), "unknown");
}

TEST(EnumNames, StereoStatus) {
  expect_enum_names<StereoStatus>([](StereoStatus s) -> const char* {
    switch (s) {
      case StereoStatus::ok: return "ok";
      case StereoStatus::too_few_views: return "fewer than two views";
      case StereoStatus::degenerate: return "rays parallel or views degenerate";
      case StereoStatus::non_finite_input: return "non-finite input";
    }
    return nullptr;
  });
  EXPECT_STREQ(to_string(StereoStatus::degenerate), "rays parallel or views degenerate");
  EXPECT_STREQ(to_string(static_cast<StereoStatus>(99)), "unknown");
}

TEST(EnumNames, Side) {
  expect_enum_names<Side>([](Side s) -> const char* {
    switch (s) {
      case Side::left: return "left";
      case Side::right: return "right";
    }
    return nullptr;
  });
}

}  // namespace
}  // namespace gazed::kin
