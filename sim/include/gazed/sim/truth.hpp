#pragma once
// Ground truth: for each camera, the angle between its optic axis (true pose, true motor
// angles) and the line from the camera to the target, and the target's distance from that axis
// (mm at the target). The same quantities as kin::HeadModel::optic_axis_error and
// optic_axis_distance, computed with the constant part of the chain folded once (tests check
// they agree).

#include "gazed/kinematics/head.hpp"
#include "gazed/sim/scenario.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace gazed::sim {

struct GazeErrors {
  std::array<double, 2> angle_rad{};    ///< left, right
  std::array<double, 2> distance_mm{};  ///< left, right
};

class TruthEvaluator {
 public:
  explicit TruthEvaluator(const kin::HeadModel& head);
  GazeErrors evaluate(const ArmPose& pose, const kin::HeadAngles& motors,
                      const kin::Vec3& target_lab) const;

 private:
  kin::HeadGeometry g_;
  kin::Mat3 eye_from_tool_rotation_;
  kin::Vec3 eye_origin_in_tool_;
  double right_minus_left_;
};

/// Statistics of a sequence of gaze errors (one camera, or both pooled).
struct ErrorStats {
  double rms_deg = 0, p95_deg = 0, max_deg = 0, mean_deg = 0;
  /// Mean over the last tenth of the sequence minus the mean over the first tenth.
  double drift_deg = 0;
  double rms_mm = 0, max_mm = 0;
  std::uint64_t samples = 0;  ///< errors counted (both cameras pooled: two per truth sample)
};

/// Accumulates the two cameras' errors sample by sample, each kept (as a float, left and right
/// in turn) for the p95 and the drift.
class ErrorAccumulator {
 public:
  void reserve(std::size_t samples) { deg_.reserve(2 * samples); }
  void add(const std::array<double, 2>& deg, const std::array<double, 2>& mm) {
    for (std::size_t side = 0; side < 2; ++side) {
      deg_.push_back(static_cast<float>(deg[side]));
      sum_deg_[side] += deg[side];
      sum_sq_deg_[side] += deg[side] * deg[side];
      sum_sq_mm_[side] += mm[side] * mm[side];
      if (deg[side] > max_deg_[side]) max_deg_[side] = deg[side];
      if (mm[side] > max_mm_[side]) max_mm_[side] = mm[side];
    }
  }
  std::size_t samples() const { return deg_.size() / 2; }
  /// Both cameras pooled: rms, mean, p95 (the ceil(0.95 n)-th smallest of the n errors), max,
  /// and the drift over max(2, n / 10) errors at each end; all zero when empty.
  ErrorStats stats() const;
  /// One camera (0 left, 1 right), the same statistics over its own errors.
  ErrorStats stats(std::size_t side) const;

 private:
  ErrorStats stats_of(std::vector<float> values, std::size_t first_side, std::size_t sides) const;
  std::vector<float> deg_;
  std::array<double, 2> sum_deg_{}, sum_sq_deg_{}, sum_sq_mm_{}, max_deg_{}, max_mm_{};
};

}  // namespace gazed::sim
