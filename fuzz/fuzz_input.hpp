#pragma once
// Turns a fuzzer's bytes into the arguments of a sequence of calls, and stops the run on a
// broken property.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string_view>

namespace gazed::fuzz {

class Input {
 public:
  Input(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  bool empty() const { return pos_ >= size_; }
  std::uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }
  /// Any double, NaN and infinities included (8 raw bytes).
  double raw_double() {
    std::uint64_t bits = 0;
    for (int i = 0; i < 8; ++i) bits = (bits << 8U) | byte();
    double d = 0;
    std::memcpy(&d, &bits, sizeof d);
    return d;
  }
  /// Up to max bytes as text.
  std::string_view text(std::size_t max) {
    const std::size_t n = std::min(max, size_ - std::min(pos_, size_));
    std::string_view s(reinterpret_cast<const char*>(data_ + pos_), n);
    pos_ += n;
    return s;
  }
  std::string_view rest() { return text(size_); }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

[[noreturn]] inline void broken(const char* what) {
  std::fprintf(stderr, "property broken: %s\n", what);
  std::abort();
}
inline void check(bool ok, const char* what) {
  if (!ok) broken(what);
}

}  // namespace gazed::fuzz
