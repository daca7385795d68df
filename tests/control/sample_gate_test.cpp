// The sample gate (control/sample_gate.hpp, docs/daemon.md "Line noise"). Expectations of the
// acceleration gate from the kinematics of a constant acceleration: a straight-line
// extrapolation over intervals dt1, dt2 misses a motion of constant acceleration a by exactly
// a dt2 (dt1 + dt2) / 2.
#include "gazed/control/sample_gate.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

namespace gazed::control {
namespace {

kin::Loc val_loc(double x, double y, double z, double o, double a, double t) {
  return kin::Loc::from_val({x, y, z, o, a, t});
}

TEST(AccelerationGate, ConstantVelocityAndTheFastestScenarioReversalPass) {
  const double dt = 0.038;  // a 37-byte frame at 9600 baud
  // 100 mm/s along Y and 5 deg/s of O: no acceleration at all.
  EXPECT_FALSE(implausible_acceleration(val_loc(1300, -98, 780, -6.4, -90, 0), 0,
                                        val_loc(1300, -94.2, 780, -6.21, -90, 0), dt,
                                        val_loc(1300, -90.4, 780, -6.02, -90, 0), 2 * dt));
  // sweep-y's reversal: 10 m/s^2, residual 10000 * 0.038 * 0.076 / 2 = 14.4 mm, under the
  // 20 m/s^2 limit's 28.9 mm (plus, at 1000 mm/s, 4 x 5 mm of stamp jitter: 49.8 mm).
  auto y = [](double t, double a) { return 500.0 + 1000.0 * t - a * t * t / 2.0; };
  EXPECT_FALSE(implausible_acceleration(val_loc(1300, y(0, 1e4), 780, 0, -90, 0), 0,
                                        val_loc(1300, y(dt, 1e4), 780, 0, -90, 0), dt,
                                        val_loc(1300, y(2 * dt, 1e4), 780, 0, -90, 0), 2 * dt));
  // Five times that (72 mm off the line) is beyond it.
  EXPECT_TRUE(implausible_acceleration(val_loc(1300, y(0, 5e4), 780, 0, -90, 0), 0,
                                       val_loc(1300, y(dt, 5e4), 780, 0, -90, 0), dt,
                                       val_loc(1300, y(2 * dt, 5e4), 780, 0, -90, 0), 2 * dt));
  // At 100 Hz on a busy host: 600 mm/s, no acceleration, the middle stamp 4 ms late (the
  // pose is where the arm was at the true time 10 ms): stamps 0, 14, 20 ms, positions 0, 6, 12.
  // The line through the first two gives 8.57 at 20 ms, 3.43 mm off, beyond the acceleration
  // allowance (20000 x 0.006 x 0.020 / 2 = 1.2 mm) plus rounding (0.75 mm); the jitter
  // allowance (6/0.014 mm/s x 5 ms x 2.86 = 6.1 mm) keeps it.
  EXPECT_FALSE(implausible_acceleration(val_loc(1300, 0, 780, 0, -90, 0), 0,
                                        val_loc(1300, 6, 780, 0, -90, 0), 0.014,
                                        val_loc(1300, 12, 780, 0, -90, 0), 0.020));
  // Times that do not increase: no verdict.
  EXPECT_FALSE(implausible_acceleration(val_loc(0, 0, 0, 0, -90, 0), 1.0,
                                        val_loc(0, 0, 0, 0, -90, 0), 1.0,
                                        val_loc(500, 0, 0, 0, -90, 0), 1.1));
}

TEST(AccelerationGate, AFlippedUnitsDigitOfAnAngleIsRefused) {
  const double dt = 0.038;
  const kin::Loc a0 = val_loc(1300, -98, 780, -6.4, -90, 0),
                 a1 = val_loc(1300, -94.2, 780, -6.2, -90, 0);
  // `T 0.0` read as `T 4.0` (bit 2 of the digit): a 4 deg turn about the approach axis, while
  // the limit allows 360 * 0.038 * 0.076 / 2 = 0.52 deg plus 0.65 deg of VAL's rounding.
  EXPECT_TRUE(
      implausible_acceleration(a0, 0, a1, dt, val_loc(1300, -90.4, 780, -6.0, -90, 4.0), 2 * dt));
  // `T 2.0` too (bit 1), but a rounding's worth (0.1 deg) is not.
  EXPECT_TRUE(
      implausible_acceleration(a0, 0, a1, dt, val_loc(1300, -90.4, 780, -6.0, -90, 2.0), 2 * dt));
  EXPECT_FALSE(
      implausible_acceleration(a0, 0, a1, dt, val_loc(1300, -90.4, 780, -6.0, -90, 0.1), 2 * dt));
  // `Z 780.0` read as `Z 788.0` (bit 3): 8 mm is within the 28.9 mm allowed (the speed gate
  // does not catch it either); `Z 740.0` (tens digit, bit 2) is caught by the speed gate.
  EXPECT_FALSE(
      implausible_acceleration(a0, 0, a1, dt, val_loc(1300, -90.4, 788, -6.0, -90, 0), 2 * dt));
  EXPECT_TRUE(implausible_motion(a1, dt, val_loc(1300, -90.4, 740, -6.0, -90, 0), 2 * dt));
}

// The gate's state: a run of refusals, and the restart gap (speed gate: 1000 mm/s plus 2 mm).
constexpr double kDt = 0.038;  // a 37-byte frame at 9600 baud
constexpr double kGap = 0.5;   // stabilization.restart_gap_ms default

/// The arm at 100 mm/s along Y, sample i.
kin::Loc walking(int i) { return val_loc(1300, -98 + 3.8 * i, 780, -6.4, -90, 0); }

TEST(SampleGate, AFlippedCoordinateIsRefusedOnceAndTheNextSampleTaken) {
  SampleGate g;
  for (int i = 0; i < 10; ++i)
    ASSERT_EQ(g.admit(walking(i), kDt * i, kGap), SampleGate::Verdict::accepted);
  // Z 780.0 read as 480.0: 300 mm in 38 ms, where 1000 mm/s allows 38 + 2 mm.
  kin::Loc flipped = walking(10);
  flipped.z = 480;
  EXPECT_EQ(g.admit(flipped, kDt * 10, kGap), SampleGate::Verdict::too_fast);
  EXPECT_EQ(g.refused_too_fast(), 1u);
  ASSERT_TRUE(g.last().has_value());
  EXPECT_EQ(g.last()->t_s, kDt * 9) << "a refused sample does not become the last";
  // The next true sample is judged against sample 9, two intervals back: taken.
  EXPECT_EQ(g.admit(walking(11), kDt * 11, kGap), SampleGate::Verdict::accepted);
  EXPECT_EQ(g.accepted(), 11u);
}

TEST(SampleGate, AJumpThatStaysIsTakenOnTheThirdSampleInARow) {
  SampleGate g;
  for (int i = 0; i < 5; ++i) g.admit(walking(i), kDt * i, kGap);
  auto moved = [](int i) {
    kin::Loc l = walking(i);
    l.z += 300;
    return l;
  };
  // 300 mm away: refused kImplausibleRun - 1 = 2 times, then taken, and the arm is there.
  EXPECT_EQ(g.admit(moved(5), kDt * 5, kGap), SampleGate::Verdict::too_fast);
  EXPECT_EQ(g.admit(moved(6), kDt * 6, kGap), SampleGate::Verdict::too_fast);
  EXPECT_EQ(g.admit(moved(7), kDt * 7, kGap), SampleGate::Verdict::accepted);
  EXPECT_EQ(g.last()->loc.z, 1080);
  EXPECT_EQ(g.refused_too_fast(), 2u);
  // The history restarted there: the next samples near it pass both gates.
  for (int i = 8; i < 12; ++i)
    EXPECT_EQ(g.admit(moved(i), kDt * i, kGap), SampleGate::Verdict::accepted) << i;
}

TEST(SampleGate, ASampleAfterTheRestartGapIsNotJudged) {
  SampleGate g;
  for (int i = 0; i < 5; ++i) g.admit(walking(i), kDt * i, kGap);
  kin::Loc far = walking(5);
  // 2000 mm in 0.6 s, beyond the 1000 * 0.6 + 2 mm the speed gate allows; taken because 0.6 s
  // is past the restart gap, after which the history starts again.
  far.z += 2000;
  EXPECT_EQ(g.admit(far, kDt * 4 + 0.6, kGap), SampleGate::Verdict::accepted);
  EXPECT_TRUE(implausible_motion(walking(4), kDt * 4, far, kDt * 4 + 0.6));
  EXPECT_EQ(g.refused_too_fast() + g.refused_too_sudden(), 0u);
}

TEST(SampleGate, AnAngularJumpWithinTheSpeedLimitIsRefusedByTheAccelerationGate) {
  SampleGate g;
  for (int i = 0; i < 5; ++i) g.admit(walking(i), kDt * i, kGap);
  // T 0.0 read as T 4.0: 4 deg in 38 ms is 105 deg/s (under 180 deg/s), but a jump of the rate.
  kin::Loc flipped = walking(5);
  flipped.t = kin::deg_to_rad(4.0);
  EXPECT_EQ(g.admit(flipped, kDt * 5, kGap), SampleGate::Verdict::too_sudden);
  EXPECT_EQ(g.refused_too_sudden(), 1u);
  EXPECT_EQ(g.refused_too_fast(), 0u);
}

// --- The residual gate ---------------------------------------------------------------------

TEST(ResidualGate, GazeDegreesOfAResidualByHand) {
  // 10 mm seen from 1000 mm: 0.01 rad = 0.5730 deg; a turn of 0.01 rad adds the same.
  PoseResidual r;
  r.position_mm = kin::Vec3(0, 6, 8);  // |(0, 6, 8)| = 10
  EXPECT_NEAR(gaze_deg(r, 1000.0), 0.5729578, 1e-6);
  r.rotation_rad = kin::Vec3(0, 0, 0.01);
  EXPECT_NEAR(gaze_deg(r, 1000.0), 2 * 0.5729578, 1e-6);
  // A target nearer than kMinLeverMm is judged from kMinLeverMm.
  EXPECT_NEAR(gaze_deg(PoseResidual{kin::Vec3(1, 0, 0), {}}, 10.0),
              kin::rad_to_deg(1.0 / kMinLeverMm), 1e-9);
}

/// A stream of samples through the gate into a filter, as the engine and the stabilizer do it:
/// what the gate releases is what the filter takes.
struct GatedTrack {
  SampleGate gate;
  PoseFilter filter{AbgGains::fading_memory(0.6), AbgGains::fading_memory(0.7)};
  std::vector<double> stepped;  // the stamps of the samples released, in order
  SampleGate::Admission feed(const kin::Loc& loc, double t_s) {
    const ResidualCheck check{&filter, 1000.0, 0.04};
    const SampleGate::Admission a = gate.admit(GatedSample{t_s, 0.0, loc}, kGap, check);
    for (std::uint8_t i = 0; i < a.count; ++i) {
      const GatedSample& g = a.release[i];
      filter.update(g.pose_t_s(), kin::Vec3(g.loc.x, g.loc.y, g.loc.z),
                    kin::lab_from_tool_rotation(g.loc.o, g.loc.a, g.loc.t));
      stepped.push_back(g.t_s);
    }
    return a;
  }
};

/// The arm along Y at 100 mm/s, then from sample `turn` on accelerating at `accel` mm/s^2.
kin::Loc track(int i, int turn = 1 << 30, double accel = 0.0) {
  const double t = kDt * i, t0 = kDt * turn;
  const double y = -98 + 100.0 * t + (i > turn ? 0.5 * accel * (t - t0) * (t - t0) : 0.0);
  return kin::Loc{1300, y, 780, kin::deg_to_rad(-6.4), kin::deg_to_rad(-90), 0};
}

TEST(ResidualGate, AFlippedMillimetreDigitThatBothGatesPassIsHeldThenRefused) {
  GatedTrack g;
  for (int i = 0; i < 20; ++i)
    ASSERT_EQ(g.feed(track(i), kDt * i).verdict, SampleGate::Verdict::accepted);
  // `Z 780.0` read as `Z 782.0` (bit 1 of the units digit): within the speed gate's 40 mm and
  // the acceleration gate's 28.9 mm, but 2 mm seen from 1000 mm is 0.115 deg of gaze.
  kin::Loc lie = track(20);
  lie.z += 2.0;
  ASSERT_FALSE(implausible_motion(track(19), kDt * 19, lie, kDt * 20));
  ASSERT_FALSE(implausible_acceleration(track(18), kDt * 18, track(19), kDt * 19, lie, kDt * 20));
  const SampleGate::Admission held = g.feed(lie, kDt * 20);
  EXPECT_EQ(held.verdict, SampleGate::Verdict::held);
  EXPECT_EQ(held.count, 0);
  // The next sample is where the motion says: the held one lied, the new one is stepped.
  const SampleGate::Admission next = g.feed(track(21), kDt * 21);
  EXPECT_EQ(next.verdict, SampleGate::Verdict::accepted);
  EXPECT_TRUE(next.refused_held);
  ASSERT_EQ(next.count, 1);
  EXPECT_EQ(next.release[0].t_s, kDt * 21);
  EXPECT_EQ(g.gate.refused_inconsistent(), 1u);
  EXPECT_EQ(g.gate.confirmed_late(), 0u);
  EXPECT_EQ(std::count(g.stepped.begin(), g.stepped.end(), kDt * 20), 0) << "the lie never stepped";
  EXPECT_EQ(g.gate.accepted(), 21u);
}

TEST(ResidualGate, ARealChangeOfMotionIsSteppedOneSampleLateInOrder) {
  GatedTrack g;
  // From sample 20 on the arm brakes at 2 m/s^2 (and reverses, to 660 mm/s by the last
  // sample): 0.5 a dt^2 = 1.44 mm off the prediction at the first sample, 0.083 deg from
  // 1000 mm, twice the floor; then more.
  for (int i = 0; i <= 20; ++i) g.feed(track(i, 20, -2e3), kDt * i);
  const SampleGate::Admission first = g.feed(track(21, 20, -2e3), kDt * 21);
  EXPECT_EQ(first.verdict, SampleGate::Verdict::held);
  const SampleGate::Admission second = g.feed(track(22, 20, -2e3), kDt * 22);
  EXPECT_EQ(second.verdict, SampleGate::Verdict::accepted);
  EXPECT_FALSE(second.refused_held);
  ASSERT_EQ(second.count, 2);
  EXPECT_EQ(second.release[0].t_s, kDt * 21);
  EXPECT_EQ(second.release[1].t_s, kDt * 22);
  EXPECT_EQ(g.gate.confirmed_late(), 1u);
  EXPECT_EQ(g.gate.refused_inconsistent(), 0u);
  // The bound opened for the manoeuvre (the held sample's residual went into its scale): the
  // samples after it go straight through.
  for (int i = 23; i < 30; ++i) {
    EXPECT_EQ(g.feed(track(i, 20, -2e3), kDt * i).verdict, SampleGate::Verdict::accepted) << i;
    EXPECT_GT(g.gate.residual_bound_deg(), 0.04) << i;
  }
  EXPECT_EQ(g.stepped.size(), 30u) << "every sample of the real motion was stepped";
}

TEST(ResidualGate, JudgesOnlyASettledFilterThatTookTheLastSample) {
  // Before kResidualMinTrack filtered samples nothing is held.
  GatedTrack g;
  kin::Loc lie = track(3);
  lie.z += 2.0;
  for (int i = 0; i < 3; ++i) g.feed(track(i), kDt * i);
  EXPECT_EQ(g.feed(lie, kDt * 3).verdict, SampleGate::Verdict::accepted);
  // A filter that did not take the last accepted sample (the engine did not step it: a phase
  // that only updates the pose) is not a reference.
  GatedTrack h;
  for (int i = 0; i < 20; ++i) h.feed(track(i), kDt * i);
  const PoseFilter stale = h.filter;
  ASSERT_EQ(h.feed(track(20), kDt * 20).count, 1);
  kin::Loc lie2 = track(21);
  lie2.z += 2.0;
  const ResidualCheck check{&stale, 1000.0, 0.04};
  EXPECT_EQ(h.gate.admit(GatedSample{kDt * 21, 0.0, lie2}, kGap, check).verdict,
            SampleGate::Verdict::accepted);
  // A floor of 0 turns the residual gate off.
  GatedTrack off;
  for (int i = 0; i < 20; ++i) off.feed(track(i), kDt * i);
  kin::Loc lie3 = track(20);
  lie3.z += 2.0;
  EXPECT_EQ(
      off.gate.admit(GatedSample{kDt * 20, 0.0, lie3}, kGap, ResidualCheck{&off.filter, 1000.0, 0})
          .verdict,
      SampleGate::Verdict::accepted);
}

}  // namespace
}  // namespace gazed::control
