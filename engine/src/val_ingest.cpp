#include "gazed/engine/val_ingest.hpp"

#include "gazed/control/joint_rounding.hpp"
#include "gazed/engine/config_binding.hpp"

#include <algorithm>
#include <cmath>

namespace gazed::engine {

ValIngest::ValIngest(const config::Config& config)
    : byte_s_(config.val.bits_per_byte() / static_cast<double>(config.val.baud)),
      joint_step_deg_(config.val.joint_step_deg),
      tool_(config.head.tool()),
      puma_(config.arm.puma()) {
  if (config.val.protocol == config::Protocol::robotalk)
    robotalk_.emplace();
  else
    poller_.emplace(probocom_poller_config(config));
}

std::optional<kin::Loc> ValIngest::to_loc(const drivers::ValSample& raw) const {
  kin::Loc loc;
  if (raw.kind == drivers::ValSample::Kind::compound) {
    loc = kin::Loc::from_val(raw.values);
  } else {
    // Precision point: joint angles through the arm's forward kinematics (TR259 13.3 datum).
    std::array<double, 6> q{};
    for (std::size_t i = 0; i < 6; ++i) q[i] = kin::deg_to_rad(raw.values[i]);
    loc = puma_.loc_from_joints(q, tool_);
  }
  if (!loc.all_finite()) return std::nullopt;
  return loc;
}

const std::vector<ValFrame>& ValIngest::on_bytes(double t_s, std::string_view bytes,
                                                 double not_before_s) {
  frames_.clear();
  if (robotalk_) {
    for (std::size_t i = 0; i < bytes.size(); ++i) {
      const auto s = robotalk_->push(bytes[i]);
      if (!s) continue;
      // The host stamps the frame at its LF; VAL took the pose about one frame's wire time
      // earlier (the frame's bytes as the codec counted them).
      const double age = static_cast<double>(robotalk_->last_frame_bytes()) * byte_s_;
      // A read that returns more than one frame (the loop was late: a loaded machine) stamps
      // each LF by the bytes behind it at the line's rate, not all at the read's time: two
      // samples with one stamp looked like an impossible jump to the plausibility gate and
      // the filter (found by the e2e tests). Never earlier than the previous sample (the
      // frames of one read are later than each other by construction).
      const double t_lf =
          std::max(t_s - static_cast<double>(bytes.size() - 1 - i) * byte_s_, not_before_s);
      frames_.push_back(ValFrame{*s, to_loc(*s), t_lf, age});
    }
  } else if (poller_) {
    poller_->on_bytes(bytes, t_s, [&](const drivers::ProbocomSample& s) {
      // PROTOCOLS.md: stamped at the reply's arrival minus half the round trip.
      frames_.push_back(ValFrame{s.sample, to_loc(s.sample), s.t_s, 0.0});
    });
  }
  return frames_;
}

double ValIngest::rounding_gaze_deg(const drivers::ValSample& raw, double lever_mm) const {
  if (raw.kind != drivers::ValSample::Kind::precision) return 0.0;
  std::array<double, 6> q{};
  for (std::size_t i = 0; i < 6; ++i) q[i] = kin::deg_to_rad(raw.values[i]);
  return control::joint_rounding_gaze_deg(puma_, tool_, q, joint_step_deg_, lever_mm);
}

void ValIngest::on_line_up() {
  if (robotalk_) robotalk_->restart();
}

void ValIngest::poll(double t_s, std::string& out) {
  if (!poller_) return;
  while (auto req = poller_->poll(t_s)) out.append(*req);
}

double ValIngest::next_deadline_s() const { return poller_ ? poller_->next_deadline_s() : kNever; }

void ValIngest::set_poll_rate_hz(double rate_hz) {
  if (poller_) poller_->set_rate_hz(rate_hz);
}

ValLineCounters ValIngest::counters() const {
  ValLineCounters c;
  c.rejects = robotalk_ ? robotalk_->rejections() : poller_->rejections();
  if (robotalk_) c.skipped_bytes = robotalk_->skipped_bytes();
  if (poller_) c.probocom = poller_->events();
  return c;
}

}  // namespace gazed::engine
