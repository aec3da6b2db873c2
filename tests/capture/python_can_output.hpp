// The lines tests/capture/python_can_interop.py "read" writes, one per message python-can read,
// and the comparison with the project's frame (capture_interop_test.cpp,
// recorded_capture_interop_test.cpp).
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <optional>
#include <sstream>
#include <string>

#include "gimbal/capture/frame.hpp"

namespace gimbal::capture::test {

/// time_us id extended remote error dlc data direction (python_can_interop.py's docstring).
struct PythonCanMessage {
  std::uint64_t time_us = 0;
  std::uint32_t id = 0;
  int extended = 0;
  int remote = 0;
  int error = 0;
  int dlc = 0;
  std::string data;  ///< hex, "-" when empty
  std::string direction;
};

inline std::optional<PythonCanMessage> parse_python_can_line(const std::string& line) {
  std::istringstream in(line);
  PythonCanMessage m;
  if (!(in >> m.time_us >> m.id >> m.extended >> m.remote >> m.error >> m.dlc >> m.data >>
        m.direction)) {
    return std::nullopt;
  }
  return m;
}

/// The frame's data as python_can_interop.py writes it: hex, "-" when none (or remote).
inline std::string data_hex(const CaptureFrame& f) {
  if (f.remote || f.dlc == 0) {
    return "-";
  }
  static const char* digits = "0123456789ABCDEF";
  std::string s;
  for (std::size_t i = 0; i < f.dlc; ++i) {
    s.push_back(digits[f.data[i] >> 4]);
    s.push_back(digits[f.data[i] & 0xF]);
  }
  return s;
}

/// EXPECTs python-can's message to be the frame (an error frame: python-can keeps only the
/// time and "error frame", no class, no data; no direction reads as rx).
inline void expect_same(const PythonCanMessage& m, const CaptureFrame& f,
                        const std::string& where) {
  EXPECT_EQ(m.time_us, f.time_us) << where;
  EXPECT_EQ(m.error, f.error ? 1 : 0) << where;
  if (f.error) {
    return;
  }
  EXPECT_EQ(m.id, f.id) << where;
  EXPECT_EQ(m.extended, f.extended ? 1 : 0) << where;
  EXPECT_EQ(m.remote, f.remote ? 1 : 0) << where;
  EXPECT_EQ(m.dlc, f.dlc) << where;
  EXPECT_EQ(m.data, data_hex(f)) << where;
  EXPECT_EQ(m.direction, f.direction == Direction::kTx ? "T" : "R") << where;
}

}  // namespace gimbal::capture::test
