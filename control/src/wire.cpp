#include "gazed/control/wire.hpp"

#include <cmath>

namespace gazed::control {

double round_velocity_dps(double velocity_dps) {
  const double r = std::round(velocity_dps * 1000.0) / 1000.0;
  return r == 0.0 ? 0.0 : r;  // never -0.000 on the wire
}

int velocity_command_bytes(double velocity_dps) {
  // 'V', the axis letter, a space, the number, '\r'. The number: an optional '-', the integer
  // digits (at least one), '.', three fraction digits.
  const double magnitude = std::fabs(velocity_dps);
  int integer_digits = 1;
  for (double p = 10.0; magnitude + 0.0005 >= p && integer_digits < 20; p *= 10.0) ++integer_digits;
  const int sign = velocity_dps < 0 ? 1 : 0;
  return 3 + sign + integer_digits + 1 + 3 + 1;
}

}  // namespace gazed::control
