#pragma once
// A target streamed by an image tracker (issue 14): the `observe` command, its reply and the
// tracker's status, as types. Engine::run(Observe) is in engine/src/observations.cpp; the
// estimation is control/target_tracker.hpp; docs/daemon.md "Target stream" the protocol.
//
// Time: t_us is when the image was taken on the host's CLOCK_MONOTONIC, in microseconds (the
// engine's clock: the daemon's seconds are CLOCK_MONOTONIC microseconds / 1e6). A tracker on
// the host reads clock_gettime(CLOCK_MONOTONIC) (Python: time.monotonic_ns() // 1000) at the
// exposure, or at the frame's arrival minus the camera's known delay.

#include "gazed/config/config.hpp"
#include "gazed/control/target_tracker.hpp"
#include "gazed/kinematics/camera.hpp"

#include <array>
#include <cstdint>
#include <optional>

namespace gazed::engine {

/// `observe`: where the target was seen at t_us; exactly one of lab_mm and pixels.
struct Observe {
  double t_us = 0;                                 ///< image time, CLOCK_MONOTONIC µs
  std::optional<kin::Vec3> lab_mm;                 ///< a LAB point, mm
  std::optional<std::array<kin::Vec2, 2>> pixels;  ///< left, right (PhysPixel coordinates)
};

/// How an observation was judged.
struct ObservationReply {
  control::ObservationVerdict verdict = control::ObservationVerdict::accepted;
  std::optional<kin::Vec3> point_lab_mm;  ///< the LAB point (pixels: the stereo midpoint)
  std::optional<double> gap_mm;           ///< pixels: the rays' closest-approach distance
};

/// The tracker's part of the status; shown once an observation has come.
struct TrackerStatus {
  bool tracking = false;      ///< the target follows the observations
  bool target_stale = false;  ///< tracking, and none accepted for tracker.stale_after_ms
  double since_last_ms = 0;   ///< since the last accepted observation arrived
  std::array<std::uint64_t, control::kObservationVerdicts> counts{};  ///< by verdict
  std::optional<double> last_gap_mm;
};

/// tracker.* of the configuration as control's settings.
control::TargetTrackerConfig tracker_config(const config::Config& c);

inline constexpr const char* kBadObservation =
    "observe: give t_us and either lab_mm [x, y, z] or pixel_left [u, v] and pixel_right [u, v]";

}  // namespace gazed::engine
