#pragma once
// Pose history (TR394 6.2's location array, made circular) and velocities by differencing
// samples `window` apart (TR394 5 eq. 6 and 6.1).

#include "gazed/control/ring_buffer.hpp"
#include "gazed/kinematics/loc.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace gazed::control {

/// One location as the host received it.
struct StampedPose {
  double t_s = 0;  ///< when VAL took the pose, host monotonic seconds (stamp minus known age)
  kin::Loc loc;    ///< as reported (mm, rad)
  kin::Vec3 position_lab = kin::Vec3::Zero();           ///< (loc.x, loc.y, loc.z), mm
  kin::Mat3 lab_from_tool = kin::Mat3::Identity();      ///< TOOL's orientation, from O, A, T
  /// The aim (tilt, left pan, right pan, rad) at this pose, cached by its user for the target
  /// generation it was computed for (0: none).
  std::array<double, 3> aim{};
  int aim_status = 0;
  std::uint64_t aim_generation = 0;
};

/// Velocity of the head pose between two samples: the LAB velocity of the TOOL origin and the
/// LAB angular velocity of TOOL, from the rotation between the two orientations (so3_log), never
/// from raw O, A, T differences.
struct PoseRate {
  kin::Vec3 velocity_lab_mm_s = kin::Vec3::Zero();
  kin::Vec3 angular_velocity_lab = kin::Vec3::Zero();  ///< rad/s; R' = [w]x R
  double dt_s = 0;                                       ///< the interval differenced
  std::size_t span = 0;                                  ///< samples apart (0: no rate)
  bool ok() const { return span > 0; }
};

class PoseHistory {
 public:
  explicit PoseHistory(std::size_t capacity) : ring_(capacity) {}

  /// Appends a pose taken at t_s (precondition: finite, after the newest held).
  void push(double t_s, const kin::Loc& loc);
  void clear() { ring_.clear(); }

  std::size_t size() const { return ring_.size(); }
  std::size_t capacity() const { return ring_.capacity(); }
  bool empty() const { return ring_.empty(); }
  /// back(0) is the newest.
  const StampedPose& back(std::size_t age = 0) const { return ring_.back(age); }
  StampedPose& back(std::size_t age = 0) { return ring_.back(age); }

  /// TR394 5 eq. 6 / 6.1: the rate between the newest sample and the one `window` samples
  /// before it (fewer when the history is shorter; no rate with fewer than two samples).
  PoseRate rate(std::size_t window) const;

  /// Mean interval between the newest samples over up to `window` intervals, s (0: unknown).
  double mean_interval_s(std::size_t window) const;

 private:
  RingBuffer<StampedPose> ring_;
};

}  // namespace gazed::control
