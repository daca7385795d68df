// The alpha-beta-gamma pose filter on known signals.
#include "gazed/control/estimator.hpp"
#include "gazed/control/so3.hpp"
#include "gazed/kinematics/loc.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace gazed::control {
namespace {

TEST(AbgGains, FadingMemoryHasATriplePoleAtTheta) {
  // Brookner's critically damped filter: the error transition (I - K H) F, built here from its
  // definition, has all three eigenvalues at theta, i.e. (M - theta I)^3 = 0.
  for (double theta : {0.0, 0.3, 0.6, 0.9}) {
    const AbgGains g = AbgGains::fading_memory(theta);
    Eigen::Matrix3d f;
    f << 1, 1, 0.5, 0, 1, 1, 0, 0, 1;
    Eigen::Matrix3d ikh = Eigen::Matrix3d::Identity();
    ikh.col(0) -= Eigen::Vector3d(g.alpha, g.beta, 2.0 * g.gamma);
    const Eigen::Matrix3d m = ikh * f - theta * Eigen::Matrix3d::Identity();
    EXPECT_LT((m * m * m).norm(), 1e-12) << theta;
    EXPECT_TRUE(g.valid()) << theta;
  }
}

TEST(AbgGains, UnstableOrNonFiniteGainsAreInvalid) {
  EXPECT_FALSE((AbgGains{0.5, 3.5, 0.1}.valid()));   // beta far beyond 4 - 2 alpha
  EXPECT_FALSE((AbgGains{0.0, 0.1, 0.0}.valid()));
  EXPECT_FALSE((AbgGains{1.2, 0.1, 0.0}.valid()));
  EXPECT_FALSE((AbgGains{0.5, 0.1, NAN}.valid()));
  EXPECT_FALSE((AbgGains{0.5, 0.1, -0.1}.valid()));
}

TEST(PoseFilter, ConstantAccelerationIsTrackedExactly) {
  // A quadratic trajectory at a constant interval: once converged the residual is zero, so the
  // estimate is exact (the g-h-k filter has no steady-state error for constant acceleration).
  PoseFilter f(AbgGains::fading_memory(0.5), AbgGains::fading_memory(0.5));
  const kin::Vec3 p0(1300, -98, 780), v0(50, -20, 10), a(-30, 12, 5);
  for (int i = 0; i < 200; ++i) {
    const double t = 0.04 * i;
    ASSERT_TRUE(f.update(t, p0 + v0 * t + 0.5 * a * t * t, kin::Mat3::Identity()));
  }
  const double t = 0.04 * 199;
  EXPECT_LT((f.state().position_lab - (p0 + v0 * t + 0.5 * a * t * t)).norm(), 1e-8);
  EXPECT_LT((f.state().velocity_lab - (v0 + a * t)).norm(), 1e-7);
  EXPECT_LT((f.state().acceleration_lab - a).norm(), 1e-6);
  // And its prediction 0.1 s ahead is the trajectory's.
  const double tp = t + 0.1;
  EXPECT_LT((f.predict(tp).position_lab - (p0 + v0 * tp + 0.5 * a * tp * tp)).norm(), 1e-7);
}

TEST(PoseFilter, ConvergesWithJitteredIntervals) {
  PoseFilter f(AbgGains::fading_memory(0.3), AbgGains::fading_memory(0.3));
  std::mt19937_64 gen(11);
  std::uniform_real_distribution<double> dt(0.03, 0.05);
  const kin::Vec3 p0(0, 0, 0), v(86.5, 0, -10);
  double t = 0;
  for (int i = 0; i < 300; ++i) {
    t += dt(gen);
    f.update(t, p0 + v * t, kin::Mat3::Identity());
  }
  EXPECT_LT((f.state().velocity_lab - v).norm(), 1e-6);
}

TEST(PoseFilter, ConstantAngularVelocityIsTracked) {
  PoseFilter f(AbgGains::fading_memory(0.4), AbgGains::fading_memory(0.4));
  const kin::Mat3 r0 = kin::lab_from_tool_rotation(kin::deg_to_rad(-6.4), kin::deg_to_rad(-90.0), 0.0);
  const kin::Vec3 w(0.02, -0.1, 0.05);
  for (int i = 0; i < 150; ++i) {
    const double t = 0.04 * i;
    f.update(t, kin::Vec3::Zero(), so3_exp(w * t) * r0);
  }
  EXPECT_LT((f.state().angular_velocity_lab - w).norm(), 1e-9);
  const double tp = 0.04 * 149 + 0.12;
  const kin::Mat3 predicted = f.predict(tp).lab_from_tool;
  EXPECT_LT(so3_log(predicted * (so3_exp(w * tp) * r0).transpose()).norm(), 1e-9);
}

TEST(PoseFilter, SmoothsRoundingNoise) {
  // Positions rounded to 0.1 mm as robotalk prints them: the filtered position is closer to
  // the truth than the readings are.
  PoseFilter f(AbgGains::fading_memory(0.6), AbgGains::fading_memory(0.6));
  const kin::Vec3 v(0, 86.5, 0);
  double raw2 = 0, est2 = 0;
  int n = 0;
  for (int i = 0; i < 2000; ++i) {
    const double t = 0.0385 * i;
    const kin::Vec3 truth(1300, -98 + v.y() * t, 780);
    const kin::Vec3 reading(std::round(truth.x() * 10) / 10, std::round(truth.y() * 10) / 10,
                            std::round(truth.z() * 10) / 10);
    f.update(t, reading, kin::Mat3::Identity());
    if (i > 100) {
      raw2 += (reading - truth).squaredNorm();
      est2 += (f.state().position_lab - truth).squaredNorm();
      ++n;
    }
  }
  EXPECT_LT(std::sqrt(est2 / n), 0.8 * std::sqrt(raw2 / n));
}

TEST(PoseFilter, RejectsOutOfOrderAndNonFiniteSamples) {
  PoseFilter f(AbgGains::fading_memory(0.6), AbgGains::fading_memory(0.6));
  EXPECT_TRUE(f.update(1.0, kin::Vec3(1, 2, 3), kin::Mat3::Identity()));
  EXPECT_FALSE(f.update(1.0, kin::Vec3(1, 2, 3), kin::Mat3::Identity()));
  EXPECT_FALSE(f.update(0.5, kin::Vec3(1, 2, 3), kin::Mat3::Identity()));
  EXPECT_FALSE(f.update(2.0, kin::Vec3(NAN, 2, 3), kin::Mat3::Identity()));
  EXPECT_EQ(f.count(), 1U);
}

TEST(PoseFilter, StampsCloserThanAMillisecondAreRefusedAndTheEstimateStaysSane) {
  // A busy host reads two frames in one chunk: the second arrives 1 µs after the first, half a
  // VAL decimal away. Those are refused (beta/dt would turn 0.05 mm into 10^4 mm/s), and the
  // filter keeps tracking the true motion: 100 mm/s along Y, sampled at 25 Hz.
  PoseFilter f(AbgGains::fading_memory(0.6), AbgGains::fading_memory(0.6));
  const kin::Mat3 r = kin::Mat3::Identity();
  int refused = 0;
  for (int i = 0; i < 200; ++i) {
    const double t = 0.04 * i;
    EXPECT_TRUE(f.update(t, kin::Vec3(1300, 100.0 * t, 780), r)) << i;
    if (!f.update(t + 1e-6, kin::Vec3(1300, 100.0 * t + 0.05, 780), r)) ++refused;
  }
  EXPECT_EQ(refused, 200);
  EXPECT_NEAR(f.state().velocity_lab.y(), 100.0, 1e-6);
  EXPECT_NEAR(f.state().position_lab.y(), 100.0 * 0.04 * 199, 1e-6);
  // 1 ms apart is accepted.
  EXPECT_TRUE(f.update(0.04 * 199 + 1e-3, kin::Vec3(1300, 100.0 * (0.04 * 199 + 1e-3), 780), r));
}

}  // namespace
}  // namespace gazed::control
