#pragma once
// The daemon's Engine against the simulated devices at the byte level, on a virtual clock:
// the same bytes the ptys carry, without the ptys. Deterministic.
#include "gazed/config/config.hpp"
#include "gazed/engine/engine.hpp"
#include "gazed/sim/device_world.hpp"

#include <functional>
#include <memory>

namespace gazed::engine::testing {

struct LoopOptions {
  config::Config config = config::defaults();
  sim::DeviceWorldConfig world{};
};

class ClosedLoop {
 public:
  explicit ClosedLoop(const LoopOptions& o) : options_(o) {
    world_ = std::make_unique<sim::DeviceWorld>(o.world, 0.0);
    engine_ = std::make_unique<Engine>(EngineSetup{o.config, o.world.geometry, {}}, 0.0);
    for (Port p = 0; p <= engine_->motor_ports(); ++p) engine_->on_line_up(p, 0.0);
    flush(0.0);
  }

  /// Runs to t_end_s; `each` is called after every event with the time.
  void run_until(double t_end_s, const std::function<void(double)>& each = {}) {
    while (t_ < t_end_s) {
      const double t = std::min({world_->next_event_s(), engine_->next_deadline_s(), t_end_s});
      t_ = std::max(t_, t);
      world_->advance(t_);
      if (world_->val_closed() != val_closed_) {
        val_closed_ = world_->val_closed();
        if (val_closed_)
          engine_->on_line_down(kValPort, t_, "end_of_file");
        else
          engine_->on_line_up(kValPort, t_);
      }
      for (auto& d : world_->take_val())
        if (!val_closed_) engine_->on_val_bytes(d.t_s, d.bytes);
      for (auto& d : world_->take_motor()) engine_->on_motor_bytes(1, d.t_s, d.bytes);
      engine_->on_tick(t_);
      flush(t_);
      if (each) each(t_);
      if (engine_->finished() && t_ >= t_end_s) break;
    }
  }

  void flush(double t) {
    for (auto& w : engine_->take_writes()) {
      if (w.port == kValPort)
        world_->host_to_val(t, w.bytes);
      else
        world_->host_to_motor(t, w.bytes);
      engine_->on_written(w.port, t);
      if (w.port != kValPort) motor_tx_ += w.bytes;
    }
    for (auto& e : engine_->take_events()) events_.push_back(e);
  }

  Engine& engine() { return *engine_; }
  sim::DeviceWorld& world() { return *world_; }
  double now() const { return t_; }
  const std::string& motor_tx() const { return motor_tx_; }
  const std::vector<LogEvent>& events() const { return events_; }

 private:
  LoopOptions options_;
  std::unique_ptr<sim::DeviceWorld> world_;
  std::unique_ptr<Engine> engine_;
  double t_ = 0;
  bool val_closed_ = false;
  std::string motor_tx_;
  std::vector<LogEvent> events_;
};

/// The defaults of a daemon run against the simulator: the circle of TR394 7.
inline LoopOptions circle_options() {
  LoopOptions o;
  o.config.stabilization.target_lab_mm = {2140, -170, 805};
  o.config.val.device = "sim";
  o.config.motors.device = "sim";
  o.world.scenario = "circle";
  return o;
}

}  // namespace gazed::engine::testing
