// The estimator's state history as CSV, and its comparison with a committed golden file
// (docs/tools/replay.md, "Golden files").
//
// The golden file holds the state at fixed intervals of the replay's time (the first step at
// or after each multiple of the interval): time, the Euler angles of C_n_m, the three biases
// and the two DTG-axis bias sigmas, and whether the estimator was aligned. compare_history()
// walks both in order and reports the first row and signal that differ by more than its
// tolerance, so a change of behaviour shows as one line naming the time and the signal.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "gimbal/replay/estimator_replay.hpp"

namespace gimbal::replay {

/// Every step, all fields (the replay's full output, states.csv).
[[nodiscard]] std::string states_csv(const std::vector<StateRecord>& states);

/// The golden form: one row per interval.
[[nodiscard]] std::string history_csv(const std::vector<StateRecord>& states, double interval_s);

struct HistoryTolerance {
  /// Angles: 1e-5 deg (0.036 arcsec), far below any physical effect, far above the
  /// last-bit differences of another compiler or an FMA-contracting target.
  double angle_deg = 1e-5;
  /// Biases and sigmas: 1e-3 deg/h (the biases are tens of deg/h, the sigmas one to hundreds).
  double bias_deg_h = 1e-3;
};

struct HistoryDiff {
  bool same = false;
  std::size_t rows_compared = 0;
  std::string message;  ///< empty when same; else the first difference, with time and signal
};

[[nodiscard]] HistoryDiff compare_history(std::string_view golden_csv, std::string_view actual_csv,
                                          const HistoryTolerance& tolerance = {});

}  // namespace gimbal::replay
