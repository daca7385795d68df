#include "gazed/control/so3.hpp"
#include "gazed/kinematics/loc.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace gazed::control {
namespace {

TEST(So3, ExpOfAnAxisVectorIsTheElementaryRotation) {
  for (double a : {0.0, 1e-9, 0.3, -2.0, 3.1}) {
    EXPECT_TRUE(so3_exp(kin::Vec3(a, 0, 0)).isApprox(kin::rot_x_matrix(a), 1e-14)) << a;
    EXPECT_TRUE(so3_exp(kin::Vec3(0, a, 0)).isApprox(kin::rot_y_matrix(a), 1e-14)) << a;
    EXPECT_TRUE(so3_exp(kin::Vec3(0, 0, a)).isApprox(kin::rot_z_matrix(a), 1e-14)) << a;
  }
}

TEST(So3, LogInvertsExpEverywhereIncludingNearPi) {
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    kin::Vec3 axis(u(gen), u(gen), u(gen));
    axis.normalize();
    // Angles from tiny to just below pi.
    const double angle = i < 500 ? 1e-10 * (i + 1) : (i < 1000 ? 3.14159 : std::fabs(u(gen)) * 3.1415);
    const kin::Vec3 w = angle * axis;
    const kin::Vec3 back = so3_log(so3_exp(w));
    EXPECT_LT((back - w).norm(), 1e-9 * std::max(1.0, angle)) << i;
  }
}

TEST(So3, LogOfAProductIsTheRelativeRotation) {
  // R_b = exp(w) R_a: log(R_b R_a^T) = w, whatever R_a is.
  const kin::Mat3 ra = kin::lab_from_tool_rotation(kin::deg_to_rad(179.9), kin::deg_to_rad(-90), 0.0);
  const kin::Vec3 w(0.01, -0.02, 0.005);
  const kin::Mat3 rb = so3_exp(w) * ra;
  EXPECT_LT((so3_log(rb * ra.transpose()) - w).norm(), 1e-14);
}

}  // namespace
}  // namespace gazed::control
