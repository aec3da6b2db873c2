// FixedRing: the firmware's one bounded FIFO (the INS queue, the fusion's history and its
// deferred measurements).
#include "gimbal/firmware/containers/fixed_ring.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace gimbal::fw {
namespace {

template <class T, std::size_t N>
std::vector<T> contents(const FixedRing<T, N>& r) {
  std::vector<T> v;
  for (std::size_t i = 0; i < r.size(); ++i) {
    v.push_back(r[i]);
  }
  return v;
}

TEST(FixedRing, PushBackRefusesWhenFullAndKeepsWhatItHas) {
  FixedRing<int, 3> r;
  EXPECT_TRUE(r.push_back(1));
  EXPECT_TRUE(r.push_back(2));
  EXPECT_TRUE(r.push_back(3));
  EXPECT_TRUE(r.full());
  EXPECT_FALSE(r.push_back(4));
  EXPECT_EQ(contents(r), (std::vector<int>{1, 2, 3}));
}

TEST(FixedRing, PushBackDroppingDropsTheOldestAndSaysSo) {
  FixedRing<int, 3> r;
  EXPECT_FALSE(r.push_back_dropping(1));
  EXPECT_FALSE(r.push_back_dropping(2));
  EXPECT_FALSE(r.push_back_dropping(3));
  EXPECT_TRUE(r.push_back_dropping(4));
  EXPECT_TRUE(r.push_back_dropping(5));
  EXPECT_EQ(contents(r), (std::vector<int>{3, 4, 5}));
  EXPECT_EQ(r.front(), 3);
  EXPECT_EQ(r.back(), 5);
}

TEST(FixedRing, ContiguousGivesTheContentsOldestFirstAlsoWhenTheyWrap) {
  FixedRing<int, 4> r;
  for (int i = 1; i <= 6; ++i) {
    (void)r.push_back_dropping(i);  // storage wraps: 5 6 3 4
  }
  const std::span<const int> s = r.contiguous();
  EXPECT_EQ(std::vector<int>(s.begin(), s.end()), (std::vector<int>{3, 4, 5, 6}));
  EXPECT_EQ(contents(r), (std::vector<int>{3, 4, 5, 6}));  // unchanged by the rotation
  (void)r.push_back_dropping(7);
  EXPECT_EQ(contents(r), (std::vector<int>{4, 5, 6, 7}));
}

TEST(FixedRing, EraseKeepsTheOrderOfTheRest) {
  FixedRing<int, 4> r;
  for (int i = 1; i <= 6; ++i) {
    (void)r.push_back_dropping(i);
  }
  r.erase(1);  // 3 [4] 5 6
  EXPECT_EQ(contents(r), (std::vector<int>{3, 5, 6}));
  r.erase(2);
  EXPECT_EQ(contents(r), (std::vector<int>{3, 5}));
  r.pop_front();
  EXPECT_EQ(contents(r), (std::vector<int>{5}));
}

TEST(FixedRing, ARuntimeCapacityBelowTheStorageBoundsItAndIsClamped) {
  FixedRing<int, 8> r;
  r.set_capacity(3);
  for (int i = 1; i <= 5; ++i) {
    (void)r.push_back_dropping(i);
  }
  EXPECT_EQ(r.size(), 3U);
  EXPECT_EQ(contents(r), (std::vector<int>{3, 4, 5}));
  r.set_capacity(0);
  EXPECT_EQ(r.capacity(), 1U);
  r.set_capacity(100);
  EXPECT_EQ(r.capacity(), 8U);
  EXPECT_TRUE(r.empty());
}

TEST(FixedRing, SlotBackDroppingHandsOutTheNewBackSlot) {
  FixedRing<int, 2> r;
  r.slot_back_dropping() = 7;
  r.slot_back_dropping() = 8;
  EXPECT_EQ(contents(r), (std::vector<int>{7, 8}));
  r.slot_back_dropping() = 9;  // full: 7 is dropped
  EXPECT_EQ(contents(r), (std::vector<int>{8, 9}));
}

}  // namespace
}  // namespace gimbal::fw
