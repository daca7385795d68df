// The alpha-beta-gamma pose filter on known signals.
#include "gazed/control/estimator.hpp"
#include "gazed/control/so3.hpp"
#include "gazed/kinematics/loc.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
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
  EXPECT_FALSE((AbgGains{0.5, 3.5, 0.1}.valid()));  // beta far beyond 4 - 2 alpha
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
  const kin::Mat3 r0 =
      kin::lab_from_tool_rotation(kin::deg_to_rad(-6.4), kin::deg_to_rad(-90.0), 0.0);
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

// A start from rest to 86.5 mm/s along Y in 1 s, the minimum-jerk profile of TR394's circle
// (sim/scenario.cpp), then on at that speed; the orientation turns about Z the same way, up to
// 0.1 rad/s. Sampled every 38.5 ms and rounded as robotalk prints (0.1 mm, 0.01°).
struct StartFromRest {
  static double distance(double t) {  // integral of v(t) = v_max * s(t / T), s minimum jerk
    if (t <= 0) return 0;
    if (t >= 1) return t - 0.5;
    return t * t * t * t * (2.5 + t * (-3.0 + t));
  }
  static kin::Vec3 position(double t) { return {1300, -98 + 86.5 * distance(t), 780}; }
  static kin::Mat3 rotation(double t) { return so3_exp(kin::Vec3(0, 0, 0.1 * distance(t))); }
  static double round_to(double x, double unit) { return std::round(x / unit) * unit; }
  static kin::Vec3 read_position(double t) {
    const kin::Vec3 p = position(t);
    return {round_to(p.x(), 0.1), round_to(p.y(), 0.1), round_to(p.z(), 0.1)};
  }
  static kin::Mat3 read_rotation(double t) {
    const double unit = kin::deg_to_rad(0.01);
    return so3_exp(kin::Vec3(0, 0, round_to(0.1 * distance(t), unit)));
  }
};

struct Errors {
  double start_max_mm = 0, steady_rms_mm = 0, start_max_rad = 0, steady_rms_rad = 0;
  int steady_samples_fast = 0, steady_samples = 0;
};

/// The filter's errors against the truth: the largest in the first 2 s (the start) and the RMS
/// from 5 s to 40 s (the steady motion), of the estimate at each sample and of the prediction
/// 80 ms ahead (what the stabilizer uses).
Errors run_start_from_rest(bool maneuver) {
  PoseFilter f(AbgGains::fading_memory(0.6), AbgGains::fading_memory(0.6));
  ManeuverGains m;
  m.enabled = maneuver;
  m.position = m.rotation = AbgGains::fading_memory(0.35);
  m.memory = 0.9;
  f.set_maneuver(m);
  Errors e;
  double p2 = 0, r2 = 0;
  for (int i = 0; i * 0.0385 < 40.0; ++i) {
    const double t = 0.0385 * i;
    EXPECT_TRUE(f.update(t, StartFromRest::read_position(t), StartFromRest::read_rotation(t)));
    if (i < 3) continue;
    const PoseEstimate ahead = f.predict(t + 0.08);
    const double ep = (ahead.position_lab - StartFromRest::position(t + 0.08)).norm();
    const double er =
        so3_log(ahead.lab_from_tool * StartFromRest::rotation(t + 0.08).transpose()).norm();
    if (t < 2.0) {
      e.start_max_mm = std::max(e.start_max_mm, ep);
      e.start_max_rad = std::max(e.start_max_rad, er);
    } else if (t >= 5.0) {
      p2 += ep * ep;
      r2 += er * er;
      ++e.steady_samples;
      if (f.position_maneuvering()) ++e.steady_samples_fast;
    }
  }
  e.steady_rms_mm = std::sqrt(p2 / e.steady_samples);
  e.steady_rms_rad = std::sqrt(r2 / e.steady_samples);
  return e;
}

TEST(PoseFilter, TheManeuverFilterFollowsAStartFromRestAndLeavesTheSteadyMotionToTheSlowOne) {
  const Errors off = run_start_from_rest(false), on = run_start_from_rest(true);
  std::printf(
      "start max %.3f -> %.3f mm, %.2e -> %.2e rad; steady rms %.4f -> %.4f mm, "
      "%.2e -> %.2e rad; fast on %d of %d steady samples\n",
      off.start_max_mm, on.start_max_mm, off.start_max_rad, on.start_max_rad, off.steady_rms_mm,
      on.steady_rms_mm, off.steady_rms_rad, on.steady_rms_rad, on.steady_samples_fast,
      on.steady_samples);
  // The start: the fast filter lags the jerk less (theta 0.35 against 0.6), by a fifth at least.
  EXPECT_LT(on.start_max_mm, 0.8 * off.start_max_mm);
  EXPECT_LT(on.start_max_rad, 0.8 * off.start_max_rad);
  // The steady motion: the slow filter's smoothing is kept (its predictions meet the rounded
  // samples the closer, so it is used, at most a tenth of the time the fast one).
  EXPECT_LE(on.steady_rms_mm, 1.1 * off.steady_rms_mm);
  EXPECT_LE(on.steady_rms_rad, 1.1 * off.steady_rms_rad);
  EXPECT_LT(on.steady_samples_fast, on.steady_samples / 10);
}

TEST(PoseFilter, TheManeuverFilterOffOrEqualIsTheSteadyFilterAlone) {
  // Off, or on with the same gains, the estimate is the steady filter's, bit for bit.
  PoseFilter alone(AbgGains::fading_memory(0.6), AbgGains::fading_memory(0.7));
  PoseFilter off = alone, same = alone;
  ManeuverGains m{false, AbgGains::fading_memory(0.35), AbgGains::fading_memory(0.35), 0.9};
  off.set_maneuver(m);
  m = {true, AbgGains::fading_memory(0.6), AbgGains::fading_memory(0.7), 0.9};
  same.set_maneuver(m);
  for (int i = 0; i < 400; ++i) {
    const double t = 0.0385 * i;
    for (PoseFilter* f : {&alone, &off, &same})
      f->update(t, StartFromRest::read_position(t), StartFromRest::read_rotation(t));
    for (const PoseFilter* f : {&off, &same}) {
      ASSERT_EQ(f->state().position_lab, alone.state().position_lab) << i;
      ASSERT_EQ(f->state().acceleration_lab, alone.state().acceleration_lab) << i;
      ASSERT_EQ(f->state().lab_from_tool, alone.state().lab_from_tool) << i;
      ASSERT_EQ(f->state().angular_velocity_lab, alone.state().angular_velocity_lab) << i;
    }
    EXPECT_FALSE(same.position_maneuvering() || same.rotation_maneuvering());
  }
}

}  // namespace
}  // namespace gazed::control
