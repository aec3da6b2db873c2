// Helpers of the [faults] config tests: the error text of a document that must be refused, one
// [[faults.event]] table.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "gimbal/scenario/config.hpp"

namespace gimbal::sim::test {

inline std::string error_of(const std::string& doc) {
  auto r = load_config_string(doc);
  EXPECT_FALSE(r.has_value()) << doc;
  return r ? std::string() : r.error();
}

inline std::string event(const std::string& body) { return "[[faults.event]]\n" + body; }

}  // namespace gimbal::sim::test
