// The golden history's row selection (state_history.hpp) with intervals no one should give but
// someone can (--golden-interval): it returns, one row per state at most, and after a hole in
// the steps it stays on the interval's grid.
#include "gimbal/replay/state_history.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

namespace gimbal::replay {
namespace {

std::vector<StateRecord> steps(std::initializer_list<double> times_s) {
  std::vector<StateRecord> v;
  for (const double t : times_s) {
    StateRecord r;
    r.t_s = t;
    v.push_back(r);
  }
  return v;
}

std::size_t rows(const std::string& csv) {
  return static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')) - 1;  // header
}

TEST(StateHistoryRows, AVanishingIntervalGivesEveryRowAndReturns) {
  // Before: `next += 1e-300` never moved next past 0.005 s: the loop ran for ever.
  EXPECT_EQ(rows(history_csv(steps({0.0, 0.005, 0.010}), 1e-300)), 3U);
  EXPECT_EQ(rows(history_csv(steps({0.0, 0.005, 0.010}), 5e-324)), 3U);  // the least double
}

TEST(StateHistoryRows, NonFiniteOrNegativeIntervalsReturn) {
  for (const double i : {std::numeric_limits<double>::quiet_NaN(),
                         std::numeric_limits<double>::infinity(), -0.1, 0.0}) {
    EXPECT_LE(rows(history_csv(steps({0.0, 0.005, 0.010}), i)), 3U) << i;
  }
}

TEST(StateHistoryRows, AfterAHoleTheRowsStayOnTheGrid) {
  // 0.1 s rows; a 5 s hole in the steps: the next row is the first step at or after 5.2 s.
  const std::string csv = history_csv(steps({0.0, 0.1, 0.15, 5.15, 5.17, 5.2, 5.25, 5.3}), 0.1);
  EXPECT_EQ(rows(csv), 5U) << csv;  // 0.0, 0.1, 5.15, 5.2, 5.3
  EXPECT_NE(csv.find("\n5.200000,"), std::string::npos) << csv;
  EXPECT_EQ(csv.find("\n5.250000,"), std::string::npos) << csv;
}

}  // namespace
}  // namespace gimbal::replay
