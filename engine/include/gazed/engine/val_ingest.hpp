#pragma once
// VAL ingest: the bytes of the VAL line in, stamped locations out (docs/daemon.md "Timing").
// robotalk frames are decoded as they arrive and stamped by their LF; probocom replies are
// polled for and stamped at the middle of their round trip. A precision point (P frame, joint
// angles) becomes a location through the arm's forward kinematics (TR259 13.3).

#include "gazed/config/config.hpp"
#include "gazed/drivers/probocom.hpp"
#include "gazed/drivers/robotalk.hpp"
#include "gazed/kinematics/loc.hpp"
#include "gazed/kinematics/puma.hpp"

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace gazed::engine {

/// One VAL frame as the engine takes it.
struct ValFrame {
  drivers::ValSample raw;
  /// The location (mm, rad); nullopt when the values give a non-finite one.
  std::optional<kin::Loc> loc;
  double t_s = 0;    ///< the host's stamp
  double age_s = 0;  ///< how long before t_s VAL took the pose (robotalk: the frame's wire time)
};

/// The VAL side's counters, for status.
struct ValLineCounters {
  drivers::ValLineRejectCounters rejects;
  std::optional<std::uint64_t> skipped_bytes;              ///< robotalk
  std::optional<drivers::ProbocomEventCounters> probocom;  ///< probocom
};

class ValIngest {
 public:
  /// `config` must have passed the loader's validation.
  explicit ValIngest(const config::Config& config);

  /// Bytes read at t_s (the read's completion): the frames they complete, in order (valid
  /// until the next call). A robotalk frame is stamped at its LF: a read holding more than
  /// one frame (a late loop) stamps each by the bytes behind it at the line's rate, never
  /// earlier than not_before_s (the last accepted sample's stamp).
  const std::vector<ValFrame>& on_bytes(double t_s, std::string_view bytes,
                                        double not_before_s = -kNever);
  /// The line opened (again): a robotalk stream is joined at its next LF.
  void on_line_up();
  /// probocom: the requests due at t_s, appended to `out`.
  void poll(double t_s, std::string& out);
  /// probocom: the next time poll() has something to do (+infinity for robotalk).
  double next_deadline_s() const;
  bool polled() const { return poller_.has_value(); }
  /// probocom: a reloaded val.poll_hz (validated with the config binding's poller config).
  void set_poll_rate_hz(double rate_hz);

  ValLineCounters counters() const;
  /// A precision point's share of the residual gate's bound: what rounding its joints to
  /// val.joint_step_deg can move the gaze seen from lever_mm (control/joint_rounding.hpp); 0
  /// for a compound transformation.
  double rounding_gaze_deg(const drivers::ValSample& raw, double lever_mm) const;

 private:
  static constexpr double kNever = std::numeric_limits<double>::infinity();
  std::optional<kin::Loc> to_loc(const drivers::ValSample& raw) const;

  double byte_s_;  ///< one byte's time on the VAL line
  double joint_step_deg_;
  kin::Loc tool_;
  kin::PumaModel puma_;
  std::optional<drivers::RobotalkDecoder> robotalk_;
  std::optional<drivers::ProbocomPoller> poller_;
  std::vector<ValFrame> frames_;
};

}  // namespace gazed::engine
