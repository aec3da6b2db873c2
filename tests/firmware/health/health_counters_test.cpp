// for_each_counter() visits every HealthCounters field once, in order, with its own value: a
// report built on it (gimbal-fw's) cannot leave a counter out.
#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cstdint>
#include <set>
#include <string>

#include "gimbal/firmware/health/health_monitor.hpp"

namespace gimbal::fw {
namespace {

TEST(HealthCounters, ForEachVisitsEveryFieldOnceInOrder) {
  std::array<std::uint32_t, kHealthCounterCount> values{};
  for (std::size_t i = 0; i < values.size(); ++i) {
    values[i] = static_cast<std::uint32_t>(100 + i);
  }
  // Every field a distinct value, in layout order.
  const auto c = std::bit_cast<HealthCounters>(values);
  std::set<std::string> names;
  std::size_t visited = 0;
  for_each_counter(c, [&](const char* name, std::uint32_t v) {
    EXPECT_EQ(v, 100 + visited) << name;
    names.insert(name);
    ++visited;
  });
  EXPECT_EQ(visited, kHealthCounterCount);
  EXPECT_EQ(names.size(), kHealthCounterCount);  // no name twice
}

}  // namespace
}  // namespace gimbal::fw
