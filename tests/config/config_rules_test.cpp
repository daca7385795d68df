// Rules between keys (docs/config.md "Rules between keys"): each expectation is derived here —
// the wire time of a VAL frame by hand, the filter's stability from its eigenvalues.

#include "gazed/config/load.hpp"

#include <Eigen/Dense>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

namespace gazed::config {
namespace {

using ::testing::HasSubstr;

LoadResult parse(const std::string& text) { return parse_config(text, "gazed.yaml"); }

bool has_error_on(const LoadResult& r, const std::string& key) {
  for (const Error& e : r.errors) {
    if (e.key == key) return true;
  }
  return false;
}

TEST(ConfigRules, InFlightNeverExceedsTheControllersBuffer) {
  EXPECT_TRUE(parse("motors: {buffer_size: 8, in_flight: 8}\n").ok());
  const LoadResult r = parse("motors: {buffer_size: 4, in_flight: 5}\n");
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].key, "motors.in_flight");
  EXPECT_EQ(r.errors[0].line, 1);
  EXPECT_THAT(r.errors[0].message, HasSubstr("more than motors.buffer_size 4"));
  // Only buffer_size in the file: the default in_flight 2 is checked against it.
  EXPECT_FALSE(parse("motors: {buffer_size: 1}\n").ok());
}

// Robotalk at 9600 8N1: a 40-byte line (PROTOCOLS.md) is 400 bits, 41.67 ms; two periods 83.3 ms.
TEST(ConfigRules, WatchdogWaitsAtLeastTwoRobotalkFrames) {
  EXPECT_TRUE(parse("watchdog: {stream_timeout_ms: 84}\n").ok());
  const LoadResult r = parse("watchdog: {stream_timeout_ms: 83}\n");
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].key, "watchdog.stream_timeout_ms");
  EXPECT_THAT(r.errors[0].message, HasSubstr("2 x 41.67 ms with robotalk at 9600 baud"));
  // At 2400 baud with 7E2 (11 bits a byte) a frame is 40 * 11 / 2400 s = 183.3 ms: 250 is too short.
  const LoadResult slow = parse("val: {baud: 2400, data_bits: 7, parity: even, stop_bits: 2}\n");
  ASSERT_FALSE(slow.ok());
  EXPECT_THAT(slow.errors[0].message, HasSubstr("2 x 183.3 ms"));
  EXPECT_TRUE(parse("val: {baud: 2400, data_bits: 7, parity: even, stop_bits: 2}\n"
                    "watchdog: {stream_timeout_ms: 367}\n")
                  .ok());
}

// Probocom polled at 5 Hz: one sample each 200 ms, so the watchdog needs 400 ms.
TEST(ConfigRules, WatchdogWaitsAtLeastTwoProbocomPolls) {
  EXPECT_TRUE(parse("val: {protocol: probocom, poll_hz: 5}\nwatchdog: {stream_timeout_ms: 400}\n").ok());
  const LoadResult r = parse("val: {protocol: probocom, poll_hz: 5}\nwatchdog: {stream_timeout_ms: 399}\n");
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].line, 2);
  EXPECT_THAT(r.errors[0].message, HasSubstr("2 x 200 ms with probocom polled at 5 Hz"));
  // The default 250 ms suits the default 15 Hz (66.7 ms).
  EXPECT_TRUE(parse("val: {protocol: probocom}\n").ok());
}

TEST(ConfigRules, ARefusedValueDoesNotAlsoBreakARule) {
  // poll_hz is refused; the watchdog rule, which reads it, stays silent.
  const LoadResult r = parse("val: {protocol: probocom, poll_hz: 0}\nwatchdog: {stream_timeout_ms: 100}\n");
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].key, "val.poll_hz");
}

// Spectral radius of the g-h-k filter's error dynamics, in the form of docs/config.md: state
// (x, v T, a T^2 / 2), prediction F, update K = (alpha, beta, gamma) on the position residual.
// gamma = 0 is the alpha-beta filter on (x, v T).
double filter_spectral_radius(double alpha, double beta, double gamma) {
  if (gamma == 0) {
    Eigen::Matrix2d f;
    f << 1, 1, 0, 1;
    const Eigen::Vector2d k(alpha, beta);
    const Eigen::Matrix2d m = (Eigen::Matrix2d::Identity() - k * Eigen::RowVector2d(1, 0)) * f;
    return m.eigenvalues().cwiseAbs().maxCoeff();
  }
  Eigen::Matrix3d f;
  f << 1, 1, 1, 0, 1, 2, 0, 0, 1;
  const Eigen::Vector3d k(alpha, beta, gamma);
  const Eigen::Matrix3d m = (Eigen::Matrix3d::Identity() - k * Eigen::RowVector3d(1, 0, 0)) * f;
  return m.eigenvalues().cwiseAbs().maxCoeff();
}

TEST(ConfigRules, PredictiveFilterGainsAreAcceptedExactlyWhenTheFilterIsStable) {
  int accepted = 0, refused = 0;
  for (double alpha = 0.05; alpha <= 1; alpha += 0.1) {
    for (double beta = 0.05; beta < 4; beta += 0.2) {
      for (double gamma : {0.0, 0.001, 0.01, 0.05, 0.1, 0.3, 0.6, 1.0, 2.0}) {
        const double rho = filter_spectral_radius(alpha, beta, gamma);
        if (std::abs(rho - 1) < 1e-3) continue;  // too close to the edge to call
        const std::string gains = "{alpha: " + std::to_string(alpha) + ", beta: " +
                                  std::to_string(beta) + ", gamma: " + std::to_string(gamma) + "}";
        for (const char* filter : {"position", "rotation"}) {
          const std::string text = std::string("stabilization: {predictive: {") + filter + ": " + gains + "}}\n";
          const LoadResult r = parse(text);
          EXPECT_EQ(r.ok(), rho < 1) << text << " spectral radius " << rho << " "
                                     << ::testing::PrintToString(r.messages());
          (r.ok() ? accepted : refused)++;
        }
      }
    }
  }
  EXPECT_GT(accepted, 100);  // the grid covers both sides of the boundary
  EXPECT_GT(refused, 100);
  EXPECT_LT(filter_spectral_radius(0.784, 0.384, 0.032), 1);  // the defaults
}

TEST(ConfigRules, UnstableFilterIsReportedOnTheKeyTheFileGives) {
  const LoadResult r = parse("stabilization:\n  predictive:\n    rotation:\n      gamma: 0.5\n");
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].key, "stabilization.predictive.rotation.gamma");
  EXPECT_EQ(r.errors[0].line, 4);
  EXPECT_THAT(r.errors[0].message, HasSubstr("unstable"));
  EXPECT_TRUE(has_error_on(parse("stabilization: {predictive: {position: {alpha: 1, beta: 2.5}}}\n"),
                           "stabilization.predictive.position.beta"));
}

TEST(ConfigRules, TheRangeMarginLeavesSomeRange) {
  EXPECT_TRUE(parse("stabilization: {range_margin_deg: 5}\nmotors: {limits: {tilt_deg: [-6, 6]}}\n").ok());
  const LoadResult r = parse("stabilization: {range_margin_deg: 5}\nmotors: {limits: {tilt_deg: [-5, 5]}}\n");
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].key, "stabilization.range_margin_deg");
  EXPECT_THAT(r.errors[0].message, HasSubstr("leaves nothing of motors.limits.tilt_deg [-5, 5]"));
}

}  // namespace
}  // namespace gazed::config
