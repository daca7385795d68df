#include "gazed/kinematics/puma.hpp"

namespace gazed::kin {

PumaModel PumaModel::rochester_lab() {
  PumaModel m;
  const double alphas_deg[6] = {-90, 0, 90, -90, 90, 0};
  for (int i = 0; i < 6; ++i) m.links[i].alpha = deg_to_rad(alphas_deg[i]);
  m.links[1].a = 650.0;
  m.links[2].d = 190.13;
  m.links[3].d = 850.0;
  m.links[5].d = 125.0;
  m.dh_from_t6 = rigid_inverse(relative_transform(nulltool()));
  return m;
}

PumaModel PumaModel::corke_puma560() {
  PumaModel m;
  const double alphas_deg[6] = {90, 0, -90, 90, -90, 0};
  for (int i = 0; i < 6; ++i) m.links[i].alpha = deg_to_rad(alphas_deg[i]);
  m.links[1].a = 431.8;
  m.links[2].d = 150.05;
  m.links[2].a = 20.3;
  m.links[3].d = 431.8;
  return m;
}

Transform PumaModel::lab_from_t6(const std::array<double, 6>& joints) const {
  Transform t = lab_from_base;
  for (std::size_t i = 0; i < 6; ++i) {
    const DhLink& l = links[i];
    t = t * rot_z(l.sign * joints[i] + l.offset) * trans(l.a, 0.0, l.d) * rot_x(l.alpha);
  }
  return t * dh_from_t6;
}

Loc PumaModel::loc_from_joints(const std::array<double, 6>& joints, const Loc& tool) const {
  return loc_from_lab_from_tool(lab_from_t6(joints) * relative_transform(tool));
}

}  // namespace gazed::kin
