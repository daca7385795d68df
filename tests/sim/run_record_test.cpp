// The record of a run (sim/loop/run_record.hpp, docs/figures.md "The record"): its derived
// columns against independent calculations (issue 10): the arm's velocity against a central
// difference of the pose and the circle's known speed, the rate before the PID against TR394
// eq. 6 worked on two samples, the gaze error against HeadModel::optic_axis_error.
#include "gazed/sim/closed_loop.hpp"
#include "gazed/sim/playback.hpp"
#include "gazed/sim/world_config.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace gazed::sim {
namespace {

struct Recorded {
  config::Config config;
  std::vector<RecordRow> rows;
};

Recorded recorded(control::Method mode, double seconds, std::vector<ModeSwitch> switches = {}) {
  Recorded r;
  r.config = config::defaults();
  r.config.stabilization.mode = mode;
  LoopOptions o = simulation_options(r.config, kin::HeadGeometry{});
  o.switches = std::move(switches);
  run_closed_loop(o, seconds, {}, false, {}, [&](const RecordRow& row) { r.rows.push_back(row); });
  return r;
}

/// The rows of VAL poses the gate took (the arm's samples), in order.
std::vector<const RecordRow*> poses(const Recorded& r) {
  std::vector<const RecordRow*> out;
  for (const RecordRow& row : r.rows)
    if (row.sample && std::isfinite(row[Col::val_x]) &&
        row.events.find("refused") == std::string::npos)
      out.push_back(&row);
  return out;
}

kin::Loc loc_of(const RecordRow& row, Col first) {
  return kin::Loc::from_val(row[first], row[col(first, 1)], row[col(first, 2)], row[col(first, 3)],
                            row[col(first, 4)], row[col(first, 5)]);
}

TEST(RunRecord, ArmVelocityIsTheCentralDifferenceOfTheReportedPoses) {
  const Recorded r = recorded(control::Method::differencing, 12.0);
  const auto p = poses(r);
  ASSERT_GT(p.size(), 250u);
  // The circle of TR394 7: 150 mm in 10.9 s, on a clock that ramps up over 1 s.
  const double speed = 2 * kin::kPi * kCircleRadiusMm / kCirclePeriodS;
  std::size_t checked = 0;
  for (std::size_t i = 1; i + 1 < p.size(); ++i) {
    const RecordRow &a = *p[i - 1], &m = *p[i], &b = *p[i + 1];
    const double dt = b.t_pose_s - a.t_pose_s;
    EXPECT_NEAR(m[Col::val_vy], (b[Col::val_y] - a[Col::val_y]) / dt, 1e-9) << m.t_s;
    EXPECT_NEAR(m[Col::val_vz], (b[Col::val_z] - a[Col::val_z]) / dt, 1e-9) << m.t_s;
    if (m.t_pose_s < 3.0) continue;
    // VAL's 0.1 mm over two intervals of ~39 ms: within 2 mm/s of the true speed.
    EXPECT_NEAR(std::hypot(m[Col::val_vy], m[Col::val_vz]), speed, 2.0) << m.t_s;
    EXPECT_NEAR(std::hypot(m[Col::true_vy], m[Col::true_vz]), speed, 0.01) << m.t_s;
    ++checked;
  }
  EXPECT_GT(checked, 200u);
  // The last pose has no successor: no central difference.
  EXPECT_TRUE(std::isnan((*p.back())[Col::val_vy]));
}

TEST(RunRecord, RateBeforeThePidIsEquation6OnTwoSamples) {
  const Recorded r = recorded(control::Method::differencing, 12.0);
  const auto p = poses(r);
  const std::size_t window = static_cast<std::size_t>(r.config.stabilization.window);
  const kin::HeadModel head(kin::HeadGeometry{}, r.config.head.tool());
  std::size_t checked = 0;
  for (std::size_t k : {std::size_t{150}, std::size_t{260}}) {
    ASSERT_LT(k, p.size());
    const RecordRow &now = *p[k], &then = *p[k - window];
    ASSERT_EQ(now.status, control::Status::ok);
    // TR394 5 eq. 6: v = (phi_(i+j) - phi_i) / dt, from the poses VAL reported.
    const kin::AimResult a_now = head.aim(loc_of(now, Col::val_x), kCircleTarget);
    const kin::AimResult a_then = head.aim(loc_of(then, Col::val_x), kCircleTarget);
    const double dt = now.t_pose_s - then.t_pose_s;
    EXPECT_NEAR(now[Col::rate_tilt], kin::rad_to_deg(a_now.angles.tilt - a_then.angles.tilt) / dt,
                1e-6);
    EXPECT_NEAR(now[Col::rate_left],
                kin::rad_to_deg(a_now.angles.pan_left - a_then.angles.pan_left) / dt, 1e-6);
    EXPECT_NEAR(now[Col::rate_right],
                kin::rad_to_deg(a_now.angles.pan_right - a_then.angles.pan_right) / dt, 1e-6);
    ++checked;
  }
  EXPECT_EQ(checked, 2u);
  // The PID iterates at the send samples only (send_every): its output holds in between.
  std::size_t held = 0;
  for (std::size_t i = 200; i < 260; ++i)
    if ((*p[i])[Col::sent_left] == 0 && (*p[i - 1])[Col::pid_left] == (*p[i])[Col::pid_left])
      ++held;
  EXPECT_GT(held, 30u);
}

TEST(RunRecord, GazeErrorIsTheOpticAxisError) {
  const Recorded r = recorded(control::Method::predictive, 8.0);
  const kin::HeadModel head(kin::HeadGeometry{}, r.config.head.tool());
  const auto circle = make_scenario("circle", 1);
  std::size_t checked = 0;
  for (const RecordRow* row : poses(r)) {
    if (!std::isfinite((*row)[Col::gaze_left])) continue;
    const kin::HeadAngles host{kin::deg_to_rad((*row)[Col::angle_tilt]),
                               kin::deg_to_rad((*row)[Col::angle_left]),
                               kin::deg_to_rad((*row)[Col::angle_right])};
    const kin::Loc val = loc_of(*row, Col::val_x);
    EXPECT_NEAR((*row)[Col::gaze_left],
                kin::rad_to_deg(head.optic_axis_error(val, host, kin::Side::left, kCircleTarget)),
                1e-9);
    // The truth: the scenario's pose at the row's time and the controller's angles there.
    const ArmPose pose = circle->arm(row->t_s);
    kin::Transform t = kin::Transform::Identity();
    t.linear() = pose.lab_from_tool;
    t.translation() = pose.position_lab;
    const kin::HeadAngles real{kin::deg_to_rad((*row)[Col::true_angle_tilt]),
                               kin::deg_to_rad((*row)[Col::true_angle_left]),
                               kin::deg_to_rad((*row)[Col::true_angle_right])};
    const kin::Loc truth = kin::loc_from_lab_from_tool(t);
    for (kin::Side side : {kin::Side::left, kin::Side::right})
      EXPECT_NEAR((*row)[side == kin::Side::left ? Col::true_gaze_left : Col::true_gaze_right],
                  kin::rad_to_deg(head.optic_axis_error(truth, real, side, kCircleTarget)), 1e-7);
    ++checked;
  }
  EXPECT_GT(checked, 150u);
}

TEST(RunRecord, EventsAndMethodSwitchesAreRows) {
  const Recorded r = recorded(control::Method::predictive, 6.0, {{3.0, control::Method::jacobian}});
  bool stabilizing = false, switched = false;
  for (std::size_t i = 0; i < r.rows.size(); ++i) {
    const RecordRow& row = r.rows[i];
    stabilizing |= row.events.find("phase stabilizing") != std::string::npos;
    if (row.sample || row.events.find("mode switching to jacobian") == std::string::npos) continue;
    switched = true;
    EXPECT_NEAR(row.t_s, 3.0, 0.05);
    // The stabilizer switches at the next sample (bumplessly): that row has the new method.
    ASSERT_LT(i + 1, r.rows.size());
    EXPECT_EQ(row.method, control::Method::predictive);
    EXPECT_EQ(r.rows[i + 1].method, control::Method::jacobian);
  }
  EXPECT_TRUE(stabilizing);
  EXPECT_TRUE(switched);
  EXPECT_EQ(r.rows.back().method, control::Method::jacobian);
}

TEST(RunRecord, CsvHasAHeaderWithUnitsAndEmptyFieldsForWhatARowLacks) {
  const std::string header = record_csv_header();
  EXPECT_EQ(header.rfind("t_s,t_pose_s,row,phase,method,status,val_x_mm,", 0), 0u);
  EXPECT_NE(header.find(",rate_tilt_dps,rate_left_dps,rate_right_dps,pid_tilt_dps,"),
            std::string::npos);
  RecordRow row;
  row.v.fill(std::nan(""));
  row[Col::val_y] = 1.5;
  row.events = "a, \"b\"";
  const std::string line = record_csv_line(row);
  EXPECT_NE(line.find(",1.50000,,"), std::string::npos) << line;
  EXPECT_NE(line.find(",\"a, \"\"b\"\"\"\n"), std::string::npos) << line;
  // As many fields as the header has (the events field quoted holds one comma).
  EXPECT_EQ(std::count(line.begin(), line.end(), ','),
            std::count(header.begin(), header.end(), ',') + 1);
}

TEST(Playback, TheArmMovesBetweenTheReportedPosesAndHoldsAtTheEnds) {
  const kin::Loc a = kin::Loc::from_val(1300, 0, 780, -6.4, -90, 0);
  const kin::Loc b = kin::Loc::from_val(1300, 10, 790, -6.4, -90, 0);
  const auto s = make_playback_scenario({{1.0, a}, {2.0, b}}, {kCircleTarget, kin::Vec3(1, 0, 0)});
  EXPECT_NEAR(s->arm(1.5).position_lab.y(), 5.0, 1e-12);
  EXPECT_NEAR(s->arm(1.5).position_lab.z(), 785.0, 1e-12);
  EXPECT_NEAR(s->arm(0.0).position_lab.y(), 0.0, 1e-12);
  EXPECT_NEAR(s->arm(9.0).position_lab.y(), 10.0, 1e-12);
  EXPECT_TRUE(s->arm(1.5).lab_from_tool.isApprox(kin::lab_from_tool(a).linear(), 1e-12));
  EXPECT_NEAR(s->target(2.0).position_lab.x(), kCircleTarget.x() + 2.0, 1e-12);
}

}  // namespace
}  // namespace gazed::sim
