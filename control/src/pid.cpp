#include "gazed/control/pid.hpp"

#include <cmath>

namespace gazed::control {

double Pid::update(double error, double dt_s) {
  // TR394 5: the integral with decay c, I_n = sum_{k<=n} c^(n-k) e_k = c I_(n-1) + e_n.
  integral_ = gains_.c * integral_ + error;
  double derivative = 0;
  if (has_previous_ && std::isfinite(dt_s) && dt_s > 0) derivative = (error - previous_error_) / dt_s;
  previous_error_ = error;
  has_previous_ = true;
  return gains_.kg * (gains_.kp * error + gains_.ki * integral_ + gains_.kd * derivative);
}

void Pid::reset() {
  integral_ = 0;
  previous_error_ = 0;
  has_previous_ = false;
}

void Pid::prime(double error) {
  integral_ = gains_.c < 1.0 ? error / (1.0 - gains_.c) : 0.0;
  previous_error_ = error;
  has_previous_ = true;
}

}  // namespace gazed::control
