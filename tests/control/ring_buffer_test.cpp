#include "gazed/control/ring_buffer.hpp"

#include <gtest/gtest.h>

namespace gazed::control {
namespace {

TEST(RingBuffer, KeepsTheNewestCapacityElementsInOrder) {
  RingBuffer<int> r(4);
  EXPECT_TRUE(r.empty());
  for (int i = 1; i <= 6; ++i) r.push(i);
  ASSERT_EQ(r.size(), 4U);
  EXPECT_TRUE(r.full());
  EXPECT_EQ(r.total_pushed(), 6U);
  // Pushed 1..6 into 4 places: 3, 4, 5, 6 remain.
  EXPECT_EQ(r.back(0), 6);
  EXPECT_EQ(r.back(3), 3);
  EXPECT_EQ(r.at(0), 3);
  EXPECT_EQ(r.at(3), 6);
}

TEST(RingBuffer, RunsOfAnyLengthStayBounded) {
  // TR394 6.2: vor1's array of locations limited the run; a circular one does not.
  RingBuffer<long> r(10);
  for (long i = 0; i < 1000000; ++i) r.push(i);
  EXPECT_EQ(r.size(), 10U);
  EXPECT_EQ(r.capacity(), 10U);
  for (std::size_t age = 0; age < 10; ++age) EXPECT_EQ(r.back(age), 999999 - static_cast<long>(age));
}

TEST(RingBuffer, ClearEmpties) {
  RingBuffer<int> r(3);
  r.push(1);
  r.push(2);
  r.clear();
  EXPECT_TRUE(r.empty());
  r.push(7);
  EXPECT_EQ(r.back(), 7);
  EXPECT_EQ(r.size(), 1U);
}

TEST(RingBuffer, ZeroCapacityIsTakenAsOne) {
  RingBuffer<int> r(0);
  r.push(1);
  r.push(2);
  EXPECT_EQ(r.capacity(), 1U);
  EXPECT_EQ(r.back(), 2);
}

}  // namespace
}  // namespace gazed::control
