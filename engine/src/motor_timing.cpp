#include "gazed/engine/motor_timing.hpp"

#include "gazed/drivers/motor_codec.hpp"

namespace gazed::engine {

control::MotorLineTiming motor_line_timing(const drivers::MotorLinks& links, double now_s,
                                           const std::array<double, 3>& commanded_dps) {
  std::array<std::size_t, 3> bytes{};
  for (kin::Axis a : kin::kAxes) {
    const std::size_t i = kin::axis_index(a);
    const auto frame = drivers::encode_motor_command(
        drivers::MotorCommand{drivers::MotorCommand::Kind::velocity, a, commanded_dps[i]});
    bytes[i] = frame ? frame->size() : drivers::kMotorLineMaxBytes;
  }
  control::MotorLineTiming line;
  line.execution_s.fill(now_s);
  for (std::size_t l = 0; l < links.line_count(); ++l)
    links.line(l).predict_execution_s(now_s, bytes, line.execution_s);
  return line;
}

}  // namespace gazed::engine
