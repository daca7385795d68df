#include "gazed/sim/playback.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <utility>

namespace gazed::sim {

namespace {

class Playback final : public Scenario {
 public:
  Playback(std::vector<PlaybackPose> poses, const TargetState& target)
      : poses_(std::move(poses)), target_(target) {
    for (const PlaybackPose& p : poses_)
      rotations_.emplace_back(kin::lab_from_tool(p.loc).linear());
  }
  std::string_view name() const override { return "playback"; }
  ArmPose arm(double t_s) const override {
    if (poses_.empty()) return {};
    const auto after = std::upper_bound(poses_.begin(), poses_.end(), t_s,
                                        [](double t, const PlaybackPose& p) { return t < p.t_s; });
    if (after == poses_.begin()) return pose(0, 0, 0.0);
    const auto i = static_cast<std::size_t>(after - poses_.begin()) - 1;
    if (after == poses_.end()) return pose(i, i, 0.0);
    const double span = after->t_s - poses_[i].t_s;
    return pose(i, i + 1, span > 0 ? (t_s - poses_[i].t_s) / span : 0.0);
  }
  TargetState target(double t_s) const override {
    return {target_.position_lab + target_.velocity_lab * t_s, target_.velocity_lab};
  }

 private:
  ArmPose pose(std::size_t a, std::size_t b, double s) const {
    const kin::Loc& la = poses_[a].loc;
    const kin::Loc& lb = poses_[b].loc;
    ArmPose p;
    p.position_lab = (1 - s) * kin::Vec3(la.x, la.y, la.z) + s * kin::Vec3(lb.x, lb.y, lb.z);
    p.lab_from_tool = rotations_[a].slerp(s, rotations_[b]).toRotationMatrix();
    return p;
  }
  std::vector<PlaybackPose> poses_;
  std::vector<Eigen::Quaterniond> rotations_;
  TargetState target_;
};

}  // namespace

std::unique_ptr<Scenario> make_playback_scenario(std::vector<PlaybackPose> poses,
                                                 const TargetState& target_at_0) {
  return std::make_unique<Playback>(std::move(poses), target_at_0);
}

}  // namespace gazed::sim
