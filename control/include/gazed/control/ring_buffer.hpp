#pragma once
// A bounded ring buffer: capacity fixed at construction (the only allocation), then push and
// read without allocating, for runs of any length (TR394 6.2 stored every location in a fixed
// array and stopped when it was full; "making the array circular would remove this limitation").

#include <cstddef>
#include <cstdint>
#include <vector>

namespace gazed::control {

template <class T>
class RingBuffer {
 public:
  /// capacity >= 1 (0 is taken as 1).
  explicit RingBuffer(std::size_t capacity) : data_(capacity == 0 ? 1 : capacity) {}

  std::size_t capacity() const { return data_.size(); }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  bool full() const { return size_ == data_.size(); }
  /// Every push since construction or clear(), including those overwritten since.
  std::uint64_t total_pushed() const { return pushed_; }

  /// Appends, overwriting the oldest element when full.
  void push(const T& value) {
    data_[head_] = value;
    head_ = head_ + 1 == data_.size() ? 0 : head_ + 1;
    if (size_ < data_.size()) ++size_;
    ++pushed_;
  }

  /// The element `age` pushes before the newest: back(0) is the newest. Precondition age < size().
  const T& back(std::size_t age = 0) const { return data_[index_of(age)]; }
  T& back(std::size_t age = 0) { return data_[index_of(age)]; }
  /// Oldest first: at(0) is the oldest held. Precondition i < size().
  const T& at(std::size_t i) const { return back(size_ - 1 - i); }
  T& at(std::size_t i) { return back(size_ - 1 - i); }

  void clear() {
    head_ = 0;
    size_ = 0;
    pushed_ = 0;
  }

 private:
  std::size_t index_of(std::size_t age) const {
    const std::size_t n = data_.size();
    return (head_ + n - 1 - age) % n;
  }

  std::vector<T> data_;
  std::size_t head_ = 0;  // where the next push goes
  std::size_t size_ = 0;
  std::uint64_t pushed_ = 0;
};

}  // namespace gazed::control
