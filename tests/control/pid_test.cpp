// TR394 5's PID against sequences worked out by hand from the report's formula
//   m_n = Kg (Kp e_n + Ki sum_{k<=n} c^(n-k) e_k + Kd (e_n - e_(n-1)) / dt).
#include "gazed/control/pid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace gazed::control {
namespace {

// TR394 7's gains: tilt (Kp, Ki, Kd, c, Kg) = (1.5, 0.1, 0.5, 0.46, 0.58), pans (1.0, 0.1, 0.5,
// 0.46, 0.58). (That gazed ships them is config's to test:
// ConfigDefaults.AreTheReportsAndProtocolsNumbers.)
constexpr PidGains kTr394TiltGains{1.5, 0.1, 0.5, 0.46, 0.58};
constexpr PidGains kTr394PanGains{1.0, 0.1, 0.5, 0.46, 0.58};

TEST(Pid, HandWorkedSequence) {
  Pid pid(kTr394PanGains);
  const double dt = 0.05;
  // n = 0, e = 1: sum = 1, no previous error so no derivative: 0.58 (1 + 0.1).
  EXPECT_NEAR(pid.update(1.0, dt), 0.58 * (1.0 + 0.1 * 1.0), 1e-12);
  // n = 1, e = 2: sum = 0.46 * 1 + 2 = 2.46; derivative (2 - 1) / 0.05 = 20.
  EXPECT_NEAR(pid.update(2.0, dt), 0.58 * (2.0 + 0.1 * 2.46 + 0.5 * 20.0), 1e-12);
  // n = 2, e = -1: sum = 0.46 * 2.46 - 1 = 0.1316; derivative (-1 - 2) / 0.05 = -60.
  EXPECT_NEAR(pid.update(-1.0, dt), 0.58 * (-1.0 + 0.1 * 0.1316 + 0.5 * -60.0), 1e-12);
  EXPECT_NEAR(pid.integral(), 0.1316, 1e-15);
}

TEST(Pid, TiltGainsHandWorked) {
  Pid pid(kTr394TiltGains);
  // e = 0.5 then 0.5 at dt = 0.1: sums 0.5 and 0.46*0.5 + 0.5 = 0.73; derivative 0 then 0.
  EXPECT_NEAR(pid.update(0.5, 0.1), 0.58 * (1.5 * 0.5 + 0.1 * 0.5), 1e-12);
  EXPECT_NEAR(pid.update(0.5, 0.1), 0.58 * (1.5 * 0.5 + 0.1 * 0.73), 1e-12);
}

TEST(Pid, IntegralDecaysByCEachIteration) {
  // Only the integral term: an impulse e_0 = 1 gives m_n = Kg Ki c^n.
  Pid pid(PidGains{0.0, 0.1, 0.0, 0.46, 0.58});
  EXPECT_NEAR(pid.update(1.0, 0.05), 0.58 * 0.1, 1e-15);
  double c_n = 1.0;
  for (int n = 1; n < 20; ++n) {
    c_n *= 0.46;
    EXPECT_NEAR(pid.update(0.0, 0.05), 0.58 * 0.1 * c_n, 1e-15) << n;
  }
}

TEST(Pid, ConstantErrorSettlesToTheGeometricSum) {
  // sum_k c^k = 1 / (1 - c): the output tends to Kg (Kp + Ki / (1 - c)) e.
  Pid pid(kTr394PanGains);
  double m = 0;
  for (int n = 0; n < 200; ++n) m = pid.update(2.0, 0.04);
  EXPECT_NEAR(m, 0.58 * (1.0 + 0.1 / (1.0 - 0.46)) * 2.0, 1e-12);
}

TEST(Pid, PrimeStartsInTheSteadyStateWithoutAKick) {
  Pid pid(kTr394TiltGains);
  pid.prime(3.0);
  EXPECT_NEAR(pid.update(3.0, 0.05), 0.58 * (1.5 + 0.1 / 0.54) * 3.0, 1e-12);
}

TEST(Pid, ANonPositiveOrNonFiniteIntervalHasNoDerivative) {
  for (double dt : {0.0, -0.1, std::numeric_limits<double>::quiet_NaN()}) {
    Pid pid(PidGains{0.0, 0.0, 1.0, 0.5, 1.0});
    pid.update(1.0, 0.1);
    EXPECT_EQ(pid.update(5.0, dt), 0.0);
  }
}

TEST(Pid, ResetForgets) {
  Pid pid(kTr394PanGains);
  pid.update(4.0, 0.05);
  pid.reset();
  EXPECT_FALSE(pid.has_previous());
  EXPECT_NEAR(pid.update(1.0, 0.05), 0.58 * 1.1, 1e-12);
}

}  // namespace
}  // namespace gazed::control
