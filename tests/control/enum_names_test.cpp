// The names of control/'s enums: the configuration's and the control socket's words for the
// methods (docs/config.md stabilization.method, gazectl mode), the status words of the daemon's
// "stabilizer_status" and gazesim's JSON, and the PID input words of stabilization.pid_input.
#include "../common/expect_enum_names.hpp"
#include "gazed/control/stabilizer.hpp"

#include <gtest/gtest.h>

#include <cstdio>

namespace gazed::control {
namespace {

using testing::expect_enum_names;

TEST(EnumNames, Method) {
  expect_enum_names<Method>([](Method m) -> const char* {
    switch (m) {
      case Method::predictive: return "predictive";
      case Method::differencing: return "differencing";
      case Method::jacobian: return "jacobian";
    }
    return nullptr;
  });
  EXPECT_EQ(method_from_string("jacobian"), Method::jacobian);
  EXPECT_EQ(method_from_string("Jacobian"), std::nullopt);
  EXPECT_STREQ(to_string(static_cast<Method>(9)), "unknown");
  // printf("%s") takes it as it is (the daemon's status line does).
  char line[40];
  std::snprintf(line, sizeof line, "mode %s", to_string(Method::differencing));
  EXPECT_STREQ(line, "mode differencing");
}

TEST(EnumNames, Status) {
  expect_enum_names<Status>([](Status s) -> const char* {
    switch (s) {
      case Status::ok: return "ok";
      case Status::warming_up: return "warming up";
      case Status::holding: return "holding";
      case Status::target_unreachable: return "target unreachable";
      case Status::no_target: return "no target";
      case Status::no_data: return "no data";
      case Status::motors_unknown: return "motor angles unknown";
      case Status::bad_sample: return "bad sample";
      case Status::non_finite: return "non-finite result";
      case Status::invalid_config: return "invalid configuration";
    }
    return nullptr;
  });
  EXPECT_STREQ(to_string(static_cast<Status>(99)), "unknown");
}

TEST(EnumNames, PidInput) {
  expect_enum_names<PidInput>([](PidInput p) -> const char* {
    switch (p) {
      case PidInput::desired_velocity: return "desired_velocity";
      case PidInput::velocity_error: return "velocity_error";
    }
    return nullptr;
  });
}

}  // namespace
}  // namespace gazed::control
