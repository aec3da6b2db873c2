// Helpers of the [faults] config tests: the error text of a document that must be refused, one
// [[faults.event]] table.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "config_expect.hpp"
#include "gimbal/scenario/config.hpp"

namespace gimbal::sim::test {

using testing::error_of;  // config_expect.hpp: the error of loading a doc that must fail

inline std::string event(const std::string& body) { return "[[faults.event]]\n" + body; }

}  // namespace gimbal::sim::test
