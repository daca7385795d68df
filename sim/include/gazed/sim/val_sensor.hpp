#pragma once
// VAL as the lab had it (TR394 4, PROTOCOLS.md): it samples the arm's location and prints it
// on a serial line, one decimal (robotalk, pushed back to back) or integers (probocom, one
// reply per host request). A frame reaches the host after its wire time at the configured baud
// (10 bits a byte at 8N1). Optional uniform noise is added before VAL rounds.

#include "gazed/sim/arm_joints.hpp"
#include "gazed/sim/rng.hpp"
#include "gazed/sim/scenario.hpp"
#include "gazed/sim/wire_format.hpp"

#include <array>
#include <cstdint>
#include <memory>
#include <string>

namespace gazed::sim {

struct ValSensorConfig {
  ValProtocol protocol = ValProtocol::robotalk;
  double baud = 9600;
  double bits_per_byte = 10;
  /// robotalk: VAL's time between the end of a frame and the start of the next.
  double frame_gap_s = 0.0;
  /// probocom: VAL's loop period; a request waits for the next pass (TR394 4: ~15 Hz in all).
  double probocom_cycle_s = 0.060;
  /// Half-widths of uniform noise on X, Y, Z (mm) and O, A, T (deg) before rounding (TR394 8).
  double noise_mm = 0.0;
  double noise_deg = 0.0;
  /// 0: numbers as short as they print (frame lengths vary with the values); N: each
  /// right-aligned in N columns (every frame the same length).
  int field_width = 0;
  /// robotalk: VAL sends precision points (`P` frames, SENDPPOINT) instead of `C` frames, the
  /// joints printed with joint_decimals fraction digits (VAL: one). Needs `arm`.
  bool precision = false;
  int joint_decimals = 1;
  /// The arm's DH table and TOOL: with it VAL knows its joint angles (P frames, probocom's
  /// answer to J); without, a J request is answered "?".
  std::optional<ArmSetup> arm;
};

/// One location frame on the VAL line.
struct ValFrame {
  std::string text;                ///< the bytes, e.g. "C 1300.0 -98.0 780.0 -6.4 -90.0 0.0\r\n"
  std::array<double, 6> values{};  ///< as the host parses them: X, Y, Z mm, O, A, T deg
  bool accepted = true;            ///< false: the host drops the line (a value out of range)
  double t_pose_s = 0;             ///< when VAL took the location (truth, not for the host)
  double t_start_s = 0;            ///< first byte on the wire
  double t_end_s = 0;              ///< last byte at the host
};

class ValSensor {
 public:
  ValSensor(const ValSensorConfig& config, const Scenario& scenario, std::uint64_t seed,
            double t0_s = 0.0);

  const ValSensorConfig& config() const { return config_; }
  double wire_time_s(std::size_t bytes) const;

  /// robotalk: the frame now on the wire (or next), produced when the previous one ended.
  const ValFrame& next_frame() const { return next_; }
  /// robotalk: the current frame is delivered; VAL starts the next.
  void pop_frame();

  /// probocom: a request's last byte reaches VAL at t_s; VAL samples and replies at its next
  /// loop pass (J: the joint angles; "?" when VAL has no arm model, or no joints for the pose).
  ValFrame answer(double t_request_arrival_s, bool joints = false);

  /// The frame VAL prints for the arm at t_s, starting on the wire at t_start_s (robotalk
  /// precision: a P frame; `joints`: the joint angles in the protocol's form).
  ValFrame frame_at(double t_pose_s, double t_start_s);
  ValFrame frame_at(double t_pose_s, double t_start_s, bool joints);
  bool knows_joints() const { return joints_ != nullptr || scenario_.joints_rad(0.0).has_value(); }

 private:
  /// A frame of these bytes: the values as the host reads them, the wire times.
  ValFrame framed(std::string text, double t_pose_s, double t_start_s) const;
  ValSensorConfig config_;
  const Scenario& scenario_;
  Rng rng_;
  std::unique_ptr<ArmJoints> joints_;
  double loop_phase_s_ = 0;
  ValFrame next_;
};

}  // namespace gazed::sim
