#pragma once
// The PID of TR394 section 5, exactly as the report writes it:
//
//   m_n = K_g ( K_p e_n + K_i sum_{k=0..n} c^(n-k) e_k + K_d (e_n - e_(n-1)) / dt )
//
// with dt the sampling interval (seconds). The decayed sum is kept as I_n = c I_(n-1) + e_n.
// The first update has no e_(n-1): its derivative term is zero (no kick from an unknown past).

#include "gazed/control/not_set.hpp"

namespace gazed::control {

/// TR394 5: (K_p, K_i, K_d, c, K_g). K_d is in seconds (it multiplies a rate of change). Unset
/// gains are NaN (not_set.hpp): gazed's are stabilization.pid.* of config's parameter table.
struct PidGains {
  double kp = kNotSet;
  double ki = kNotSet;
  double kd = kNotSet;
  double c = kNotSet;
  double kg = kNotSet;
  bool operator==(const PidGains&) const = default;
};

class Pid {
 public:
  explicit Pid(const PidGains& gains) : gains_(gains) {}

  /// One iteration: the error e_n and the interval dt since the previous one (s). A dt that is
  /// not positive and finite gives a zero derivative term for this iteration.
  double update(double error, double dt_s);

  /// Forgets every past error.
  void reset();
  /// Sets the state as if `error` had been the input forever: I = e / (1 - c) and e_(n-1) = e,
  /// so that the next update with the same error has no derivative kick.
  void prime(double error);

  const PidGains& gains() const { return gains_; }
  void set_gains(const PidGains& g) { gains_ = g; }
  /// The decayed sum of errors, sum_k c^(n-k) e_k.
  double integral() const { return integral_; }
  bool has_previous() const { return has_previous_; }

 private:
  PidGains gains_;
  double integral_ = 0;
  double previous_error_ = 0;
  bool has_previous_ = false;
};

}  // namespace gazed::control
