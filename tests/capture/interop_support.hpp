// What the interop tests share: the common tools' paths (configure time), the work folder, and
// running a tool with an argument vector (run_program: no shell between the test and the tool).
#pragma once

#include <fstream>
#include <string>
#include <vector>

#include "gimbal/platform/linux/run_program.hpp"

namespace gimbal::capture::test {

inline const std::string kPython = GIMBAL_PYTHON3;
inline const std::string kAsc2log = GIMBAL_ASC2LOG;  ///< empty: not found at configure time
inline const std::string kLog2asc = GIMBAL_LOG2ASC;  ///< empty: not found at configure time
inline const std::string kScript = std::string(GIMBAL_CAPTURE_TEST_DIR) + "/python_can_interop.py";
inline const std::string kWork = GIMBAL_CAPTURE_WORK_DIR;

/// The tool's exit status; -1 when it could not start or ended on a signal.
inline int run(const std::vector<std::string>& args) {
  auto rc = platform::linux_os::run_program(args);
  return rc ? *rc : -1;
}

inline bool python_can_available() { return run({kPython, "-c", "import can"}) == 0; }

inline std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) {
    out.push_back(l);
  }
  return out;
}

}  // namespace gimbal::capture::test
