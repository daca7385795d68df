#include "gazed/serial/capture_recorder.hpp"

#include <chrono>
#include <utility>

namespace gazed::serial {

std::optional<drivers::CapturePort> capture_port(std::string_view line_name) {
  return common::enum_from_name<drivers::CapturePort>(line_name);
}

double seconds_between(Clock::time_point start, Clock::time_point t) {
  const std::int64_t ns = (t - start).count();
  return static_cast<double>(ns / 1'000'000'000) + static_cast<double>(ns % 1'000'000'000) * 1e-9;
}

CaptureRecorder::CaptureRecorder(std::ostream& out, std::span<const drivers::CaptureHeader> header,
                                 Clock::time_point start)
    : writer_(out), start_(start) {
  if (auto error = writer_.begin(header, 0.0)) fail("header: " + *error);
}

void CaptureRecorder::on_chunk(Clock::time_point t, std::string_view port, Direction dir,
                               std::string_view bytes) {
  const auto capture = capture_port(port);
  if (!capture) {
    fail("port \"" + std::string(port) + "\" is none of val, motor, motor.T, motor.L, motor.R");
    return;
  }
  const auto direction =
      dir == Direction::rx ? drivers::CaptureDirection::rx : drivers::CaptureDirection::tx;
  if (auto error = writer_.record(seconds_between(start_, t), *capture, direction, bytes)) {
    fail(std::move(*error));
    return;
  }
  if (!bytes.empty()) ++records_;
}

void CaptureRecorder::comment(std::string_view text) {
  if (auto error = writer_.comment(text)) fail(std::move(*error));
}

void CaptureRecorder::fail(std::string message) {
  ++errors_;
  last_error_ = std::move(message);
}

}  // namespace gazed::serial
