#include "gazed/control/wire.hpp"

#include <cmath>

namespace gazed::control {

double round_velocity_dps(double velocity_dps) {
  const double r = std::round(velocity_dps * 1000.0) / 1000.0;
  return r == 0.0 ? 0.0 : r;  // never -0.000 on the wire
}

}  // namespace gazed::control
