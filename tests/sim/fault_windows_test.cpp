// Repeated faults (FaultConfig::*_every_s, jitter_s; the soak of issue 15): each window inside
// its period, at an offset within the jitter, reproducible from the seed; a world that repeats
// its stall, silence and floods counts each one.
#include "gazed/sim/device_world.hpp"

#include <gtest/gtest.h>

namespace gazed::sim {
namespace {

TEST(FaultWindows, EachRepeatLiesInItsOwnPeriodWithinTheJitter) {
  const FaultWindows w{7.0, 800.0, 30.0, 2.0, 12345};
  EXPECT_EQ(w.start(0), 7.0);  // the first at at_s, as a one-shot fault
  double offsets = 0;
  for (long long k = 1; k < 200; ++k) {
    const double period = 7.0 + 30.0 * static_cast<double>(k);
    EXPECT_GE(w.start(k), period);
    EXPECT_LE(w.start(k), period + 2.0);
    EXPECT_DOUBLE_EQ(w.end(k), w.start(k) + 0.8);
    // Inside the window it is found, just outside it is not.
    EXPECT_EQ(w.window_at(w.start(k)), k);
    EXPECT_EQ(w.window_at(w.end(k) - 1e-6), k);
    EXPECT_EQ(w.window_at(w.end(k) + 1e-6), -1);
    EXPECT_EQ(w.window_at(period - 1e-6), -1);
    offsets += w.start(k) - period;
  }
  // Random offsets, not all the same: their mean near half the jitter (199 draws, sd ~0.04 s).
  EXPECT_NEAR(offsets / 199.0, 1.0, 0.25);
  // The same key gives the same times; another key others.
  const FaultWindows same{7.0, 800.0, 30.0, 2.0, 12345}, other{7.0, 800.0, 30.0, 2.0, 999};
  EXPECT_EQ(same.start(5), w.start(5));
  EXPECT_NE(other.start(5), w.start(5));
}

TEST(FaultWindows, NoRepeatWithoutAPeriodAndNeverBeforeTheFirst) {
  const FaultWindows once{5.0, 1000.0, 0.0, 2.0, 1};
  EXPECT_EQ(once.window_at(5.5), 0);
  EXPECT_EQ(once.window_at(35.5), -1);
  EXPECT_EQ(once.window_at(4.9), -1);
  const FaultWindows off{-1.0, 1000.0, 30.0, 2.0, 1};
  EXPECT_EQ(off.window_at(100.0), -1);
  // A jitter larger than the period's room is capped: the window still ends in its period.
  const FaultWindows tight{0.0, 900.0, 1.0, 5.0, 3};
  for (long long k = 1; k < 50; ++k) EXPECT_LE(tight.end(k), static_cast<double>(k + 1) + 1e-12);
}

TEST(FaultWindows, AWorldRepeatingItsFaultsCountsEachOne) {
  DeviceWorldConfig c;
  c.seed = 4;
  FaultConfig& f = c.faults;
  f.jitter_s = 0.5;
  f.stall_at_s = 1.0, f.stall_ms = 300, f.stall_every_s = 2.0;
  f.motor_silent_at_s = 1.5, f.motor_silent_ms = 200, f.motor_silent_every_s = 2.0;
  f.flood_at_s = 0.5, f.flood_count = 12, f.flood_every_s = 2.0;
  f.val_flood_at_s = 0.2, f.val_flood_ms = 100, f.val_flood_hz = 200, f.val_flood_every_s = 2.0;
  DeviceWorld world(c);
  world.advance(10.0);
  const WorldStats s = world.summary();
  // Periods start at 1, 3, 5, 7, 9 (stall), 1.5 .. 9.5 (silence), 0.5 .. 8.5 (floods), 0.2 ..
  // 8.2 (VAL floods), each within 0.5 s after: five of each by 10 s.
  EXPECT_EQ(s.stalls, 5u);
  EXPECT_EQ(s.stall_stops_ms.size(), 5u);
  EXPECT_EQ(s.motor_silences, 5u);
  EXPECT_EQ(s.controller_floods, 5u);
  EXPECT_EQ(s.flooded_commands, 5u * 12u);
  EXPECT_EQ(s.val_floods, 5u);
  EXPECT_EQ(s.flood_frames, 5u * 20u);  // 100 ms at 200 Hz each
  // No host: the motors never moved, so each stall found them stopped at its first event (the
  // truth samples come every ms).
  for (double ms : s.stall_stops_ms) {
    EXPECT_GE(ms, 0.0);
    EXPECT_LE(ms, 1.0 + 1e-9);
  }
}

}  // namespace
}  // namespace gazed::sim
