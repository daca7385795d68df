#include "gazed/serial/byte_stream.hpp"

#include <algorithm>

namespace gazed::serial {

std::string_view to_string(Direction dir) { return dir == Direction::rx ? "rx" : "tx"; }

std::string_view to_string(CloseReason reason) {
  switch (reason) {
    case CloseReason::stopped: return "stopped";
    case CloseReason::end_of_file: return "end of file";
    case CloseReason::read_error: return "read error";
    case CloseReason::write_error: return "write error";
    case CloseReason::end_of_data: return "end of data";
  }
  return "(invalid close reason)";
}

std::string_view to_string(StreamEvent::Kind kind) {
  switch (kind) {
    case StreamEvent::Kind::opened: return "opened";
    case StreamEvent::Kind::closed: return "closed";
    case StreamEvent::Kind::open_failed: return "open failed";
  }
  return "(invalid event kind)";
}

std::string_view to_string(WriteResult result) {
  switch (result) {
    case WriteResult::queued: return "queued";
    case WriteResult::refused_closed: return "refused: closed";
    case WriteResult::refused_full: return "refused: queue full";
  }
  return "(invalid write result)";
}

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
