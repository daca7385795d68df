#include "gazed/serial/byte_stream.hpp"

#include <algorithm>

namespace gazed::serial {

void StreamHooks::received(Clock::time_point t, std::string_view bytes) {
  ++counters.chunks_read;
  counters.bytes_read += bytes.size();
  counters.largest_read_chunk = std::max(counters.largest_read_chunk, bytes.size());
  if (recorder_) recorder_->on_chunk(t, name_, Direction::rx, bytes);
  if (handlers_.on_read) handlers_.on_read(t, bytes);
}

void StreamHooks::sent(Clock::time_point t, std::string_view bytes) {
  ++counters.chunks_written;
  counters.bytes_written += bytes.size();
  if (recorder_) recorder_->on_chunk(t, name_, Direction::tx, bytes);
}

void StreamHooks::event(const StreamEvent& event) const {
  if (handlers_.on_event) handlers_.on_event(event);
}

}  // namespace gazed::serial
