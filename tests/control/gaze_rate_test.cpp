// Aim rates from the Jacobian's translation columns and the pose twist, against central
// differences of the forward aim, and TR394 8's numbers (ERRATA "Numbers the reports state").
#include "gazed/control/gaze_rate.hpp"
#include "gazed/control/history.hpp"
#include "gazed/control/so3.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace gazed::control {
namespace {

struct Motion {
  kin::Vec3 p0, v;
  kin::Mat3 r0;
  kin::Vec3 w;
  kin::Vec3 position(double t) const { return p0 + v * t + kin::Vec3(0, 0, 20.0 * std::sin(t)); }
  kin::Vec3 velocity(double t) const { return v + kin::Vec3(0, 0, 20.0 * std::cos(t)); }
  kin::Mat3 rotation(double t) const { return so3_exp(w * t) * r0; }
};

AxisArray aim_at(const kin::HeadModel& head, const Motion& m, double t, const kin::Vec3& target) {
  return to_array(head.aim(loc_from_pose(m.position(t), m.rotation(t)), target).angles);
}

TEST(AimRate, MatchesCentralDifferencesOfTheAim) {
  const kin::HeadModel head;
  std::mt19937_64 gen(21);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    Motion m{kin::Vec3(1300 + 50 * u(gen), -98 + 50 * u(gen), 780 + 50 * u(gen)),
             kin::Vec3(100 * u(gen), 100 * u(gen), 100 * u(gen)),
             kin::lab_from_tool_rotation(kin::deg_to_rad(-6.4 + 20 * u(gen)),
                                         kin::deg_to_rad(-90 + (i % 2 ? 0.0 : 15 * u(gen))),
                                         kin::deg_to_rad(10 * u(gen))),
             kin::Vec3(0.1 * u(gen), 0.1 * u(gen), 0.1 * u(gen))};
    const kin::Vec3 target0(2140 + 100 * u(gen), -170 + 100 * u(gen), 805 + 100 * u(gen));
    const kin::Vec3 target_v(30 * u(gen), 30 * u(gen), 30 * u(gen));
    const double t = 0.3, h = 1e-5;
    const kin::AimWithJacobian aj =
        head.aim_and_jacobian(loc_from_pose(m.position(t), m.rotation(t)), target0 + target_v * t);
    ASSERT_TRUE(aj.aim.ok());
    const AxisArray rate =
        aim_rate(aj.jacobian, m.position(t), m.velocity(t), m.w, target0 + target_v * t, target_v);
    const AxisArray plus = aim_at(head, m, t + h, target0 + target_v * (t + h));
    const AxisArray minus = aim_at(head, m, t - h, target0 + target_v * (t - h));
    for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR(rate[k], (plus[k] - minus[k]) / (2 * h), 1e-8) << i;
  }
}

TEST(AimRate, AtAPoseEqualsAtItsLocation) {
  // aim_and_rate_at_pose (no O, A, T) against aim_and_jacobian at the pose's VAL location.
  const kin::HeadModel head;
  std::mt19937_64 gen(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 300; ++i) {
    const kin::Vec3 p(1300 + 80 * u(gen), -98 + 80 * u(gen), 780 + 80 * u(gen));
    const kin::Mat3 r = so3_exp(kin::Vec3(0.3 * u(gen), 0.3 * u(gen), 0.3 * u(gen))) *
                        kin::lab_from_tool_rotation(kin::deg_to_rad(-6.4), kin::deg_to_rad(-90), 0);
    const kin::Vec3 v(90 * u(gen), 90 * u(gen), 90 * u(gen)), w(0.1 * u(gen), 0.1 * u(gen), 0.1 * u(gen));
    const kin::Vec3 l(2140 + 200 * u(gen), -170 + 200 * u(gen), 805 + 200 * u(gen)), ld(20 * u(gen), 0, 0);
    const AimAndRate at = aim_and_rate_at_pose(head, p, r, v, w, l, ld);
    const kin::AimWithJacobian ref = head.aim_and_jacobian(loc_from_pose(p, r), l);
    ASSERT_EQ(at.status, ref.aim.status);
    const AxisArray ref_rate = aim_rate(ref.jacobian, p, v, w, l, ld);
    const AxisArray ref_aim = to_array(ref.aim.angles);
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_NEAR(at.aim[k], ref_aim[k], 1e-12);
      EXPECT_NEAR(at.rate[k], ref_rate[k], 1e-12);
    }
  }
}

TEST(AimRate, AgreesWithTheFullJacobianTimesOatRatesAwayFromTheDegeneracy) {
  // TR394 6.1: J (x', y', z', o', a', t'), with the o, a, t rates of a smooth O, A, T path.
  const kin::HeadModel head;
  const kin::Loc loc0 = kin::Loc::from_val(1300, -98, 780, -6.4, -70, 12);
  const Eigen::Matrix<double, 6, 1> rates = (Eigen::Matrix<double, 6, 1>() << 20, -86.5, 5, 0.1, -0.05, 0.08).finished();
  const kin::Vec3 target(2140, -170, 805);
  const kin::AimWithJacobian aj = head.aim_and_jacobian(loc0, target);
  const Eigen::Vector3d full = aj.jacobian * rates;
  // The angular velocity of that O, A, T path, from the rotation it makes over a short time.
  const double h = 1e-6;
  const kin::Loc loc1 = kin::Loc::from_vector(loc0.vector() + h * rates);
  const kin::Loc locm = kin::Loc::from_vector(loc0.vector() - h * rates);
  const kin::Vec3 w = so3_log(kin::lab_from_tool_rotation(loc1.o, loc1.a, loc1.t) *
                              kin::lab_from_tool_rotation(locm.o, locm.a, locm.t).transpose()) / (2 * h);
  const AxisArray r = aim_rate(aj.jacobian, kin::Vec3(loc0.x, loc0.y, loc0.z), rates.head<3>(), w, target,
                               kin::Vec3::Zero());
  for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR(r[k], full(static_cast<Eigen::Index>(k)), 1e-8);
}

TEST(AimRate, Tr394Section8TranslationSweep) {
  // Arm at (1300, 0, 1000, -6.4, -90, 0) moving +Y at 1000 mm/s, target (11300, -82.55, 1214.3):
  // the tilt rate is exactly 0 (the target is on the line y_e = ALT_OFFSET) and both pans move
  // at close to 0.1 rad/s, by the Jacobian and by differencing alike.
  const kin::HeadModel head;
  const kin::Vec3 target(11300, -82.55, 1214.3);
  const kin::Loc loc = kin::Loc::from_val(1300, 0, 1000, -6.4, -90, 0);
  const kin::AimWithJacobian aj = head.aim_and_jacobian(loc, target);
  ASSERT_TRUE(aj.aim.ok());
  const AxisArray j = aim_rate(aj.jacobian, kin::Vec3(1300, 0, 1000), kin::Vec3(0, 1000, 0),
                               kin::Vec3::Zero(), target, kin::Vec3::Zero());
  EXPECT_NEAR(j[0], 0.0, 1e-9);
  EXPECT_NEAR(j[1], 0.1, 0.002);
  EXPECT_NEAR(j[2], 0.1, 0.002);
  // Differencing ten 1 ms ticks (TR394 8's data set).
  PoseHistory h(32);
  for (int i = 0; i <= 10; ++i) h.push(0.001 * i, kin::Loc::from_val(1300, 1.0 * i, 1000, -6.4, -90, 0));
  const AxisArray a_then = to_array(head.aim(h.back(10).loc, target).angles);
  const AxisArray a_now = to_array(head.aim(h.back(0).loc, target).angles);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR((a_now[k] - a_then[k]) / 0.010, j[k], 1e-5) << k;
}

TEST(AimRate, Tr394Section8OSweepAndItsNoise) {
  // O moving at 0.1 rad/s (5.73° in 1000 ticks of 1 ms, ERRATA 10) gives a pan rate near
  // 5.73 °/s. With ±0.1° noise on O and differencing over 10 ticks the rate spans roughly
  // -14 to +24 °/s (TR394 8).
  const kin::HeadModel head;
  const kin::Vec3 target(11300, -82.55, 1214.3);
  auto pan_dps = [&](double o0_deg, double o1_deg) {
    const double a0 = head.aim(kin::Loc::from_val(1300, 0, 1000, o0_deg, -90, 0), target).angles.pan_left;
    const double a1 = head.aim(kin::Loc::from_val(1300, 0, 1000, o1_deg, -90, 0), target).angles.pan_left;
    return kin::rad_to_deg((a1 - a0) / 0.010);
  };
  const double clean = pan_dps(-6.40, -6.40 + 0.0573);
  EXPECT_NEAR(std::fabs(clean), 5.73, 0.1);
  std::mt19937_64 gen(8);
  std::uniform_real_distribution<double> noise(-0.1, 0.1);
  double lo = 1e9, hi = -1e9;
  for (int i = 0; i < 20000; ++i) {
    const double r = std::fabs(clean) / clean * pan_dps(-6.40 + noise(gen), -6.40 + 0.0573 + noise(gen));
    lo = std::min(lo, r);
    hi = std::max(hi, r);
  }
  // The extremes are 5.73 -+ 0.2° / 10 ms = -14.3 and +25.7 °/s.
  EXPECT_GT(lo, -14.3 - 0.3);
  EXPECT_LT(hi, 25.7 + 0.3);
  EXPECT_LT(lo, -12.0);
  EXPECT_GT(hi, 22.0);
}

}  // namespace
}  // namespace gazed::control
