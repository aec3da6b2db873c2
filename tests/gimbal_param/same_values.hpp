// Test helper: the values a dump was made from against what parse_params read back, by name
// (a TOML table has no order), bit for bit.
#pragma once

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "param_file.hpp"

namespace gimbal::tools::param::test {

inline void expect_same_values(const std::vector<ParamValue>& read,
                               const std::vector<ParamValue>& written) {
  ASSERT_EQ(read.size(), written.size());
  std::map<std::string, double> by_name;
  for (const ParamValue& v : read) {
    by_name[v.name] = v.value;
  }
  for (const ParamValue& v : written) {
    ASSERT_EQ(by_name.count(v.name), 1U) << v.name;
    EXPECT_EQ(std::bit_cast<std::uint64_t>(by_name[v.name]), std::bit_cast<std::uint64_t>(v.value))
        << v.name;
  }
}

}  // namespace gimbal::tools::param::test
