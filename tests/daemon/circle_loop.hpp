#pragma once
// The closed loop as the daemon's tests run it: the circle of TR394 7, aimed at its target.

#include "gazed/sim/closed_loop.hpp"

namespace gazed::testing_loops {

inline sim::LoopOptions circle_loop() {
  sim::LoopOptions o;
  o.config.stabilization.target_lab_mm = {2140, -170, 805};
  o.config.val.device = "sim";
  o.config.motors.device = "sim";
  o.world.scenario = "circle";
  return o;
}

}  // namespace gazed::testing_loops
