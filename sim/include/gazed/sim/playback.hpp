#pragma once
// A recorded VAL line as the simulated world's arm (gazereplay of a VAL-only capture,
// docs/replay.md "A VAL capture alone"): VAL's bytes played at the times they were received,
// and the arm's motion the poses they carry, so that the simulated head and motor controller
// close the loop on a real motion and the ground truth is against that motion.

#include "gazed/kinematics/loc.hpp"
#include "gazed/sim/scenario.hpp"

#include <memory>
#include <string>
#include <vector>

namespace gazed::sim {

/// One pose VAL reported, at the time VAL took it (s, the capture's clock).
struct PlaybackPose {
  double t_s = 0;
  kin::Loc loc;
};

/// The arm between the poses (position linear, orientation by slerp; before the first and
/// after the last: held) and a target moving at a constant velocity from t = 0.
std::unique_ptr<Scenario> make_playback_scenario(std::vector<PlaybackPose> poses,
                                                 const TargetState& target_at_0);

/// One chunk of VAL's bytes as the host received it (the time its last byte arrived).
struct PlaybackChunk {
  double t_s = 0;
  std::string bytes;
};

/// What the world plays instead of its simulated VAL (DeviceWorldConfig::val_playback).
struct ValPlayback {
  std::vector<PlaybackChunk> chunks;  ///< in time order
  std::vector<PlaybackPose> poses;    ///< in time order, at least one
  TargetState target;                 ///< at t = 0
};

}  // namespace gazed::sim
