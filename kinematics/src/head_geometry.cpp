#include "gazed/kinematics/head_geometry.hpp"

namespace gazed::kin {

std::optional<HeadGeometry> head_profile(std::string_view name) {
  HeadGeometry g;  // defaults are the tr394 set (TR394 10 table, AZ from TR259 13.1)
  if (name == "tr394") return g;
  if (name == "tr394-text") {  // ERRATA 7: TR394 2.2 text gives TOOL_X_OFFSET = 68.95
    g.tool_x_offset = 68.95;
    return g;
  }
  if (name == "tr259") {  // TR259 13.1: no TOOL_X_OFFSET, asymmetric cameras
    g.tool_x_offset = 0.0;
    g.left_offset = -12.7;
    g.right_offset = 152.4;
    return g;
  }
  return std::nullopt;
}

std::vector<std::string> head_profile_names() { return {"tr394", "tr394-text", "tr259"}; }

}  // namespace gazed::kin
