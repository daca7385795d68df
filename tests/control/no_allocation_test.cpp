// step() (and reconfigure() when the history ring is large enough) allocates nothing (STYLE.md: no allocation in the per-sample path): every global
// operator new in this test binary is counted.
#include "gazed/control/stabilizer.hpp"

#include "shipped.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

namespace {
std::atomic<long> g_allocations{0};
}

// Kept out of line: inlined into a `delete`, GCC would take the std::free for a mismatch with
// the (replaced) operator new it cannot see through.
__attribute__((noinline)) void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
__attribute__((noinline)) void operator delete(void* p) noexcept { std::free(p); }
__attribute__((noinline)) void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace gazed::control {
namespace {

TEST(NoAllocation, StepTickAndReconfigureDoNotAllocate) {
  const kin::HeadModel head;
  Stabilizer s(head, test::shipped_config());
  const kin::Vec3 target(2140, -170, 805);
  s.set_motor_angles(head.aim(kin::Loc::from_val(1300, 52, 780, -6.4, -90, 0), target).angles, 0.0);
  s.set_target(target, kin::Vec3(0, 10, 0), 0.0);
  const long before = g_allocations.load();
  for (int i = 1; i < 3000; ++i) {
    const double t = 0.0385 * i, w = 2 * kin::kPi / 10.9;
    if (i % 1000 == 0) s.set_method(static_cast<Method>((i / 1000) % 3));
    if (i % 1000 == 500) {  // a reload: new gains, window and limits (the ring holds 256)
      StabilizerConfig next = s.config();
      next.method = static_cast<Method>((i / 1000 + 1) % 3);
      next.pan_pid.kp += 0.1;
      next.window = 20 + static_cast<std::size_t>(i / 1000);
      next.pan_limits.max_velocity_rad_s *= 0.9;
      s.reconfigure(next);
    }
    s.step(PoseSample{t, 0.0385,
                      kin::Loc::from_val(1300, -98 + 150 * std::cos(w * t), 780 + 150 * std::sin(w * t), -6.4, -90, 0)},
           t);
    s.observe_motor_angle(Axis::left, 0.0, t);
    s.tick(t + 0.001);
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
}

}  // namespace
}  // namespace gazed::control
