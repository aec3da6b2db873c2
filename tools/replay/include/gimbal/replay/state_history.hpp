// The estimator's state history as CSV, and its comparison with a committed golden file
// (docs/tools/replay.md, "Golden files").
//
// The golden file holds the state at fixed intervals of the replay's time (the first step at
// or after each multiple of the interval): time, the Euler angles of C_n_m, the three biases
// and the two DTG-axis bias sigmas, and whether the estimator was aligned. compare_history()
// walks both in order and reports the first row and signal that differ by more than its
// tolerance, so a change of behaviour shows as one line naming the time and the signal.
//
// Streaming (docs/tools/replay.md, "Streaming"): states_csv() and history_csv() are the header
// and one row per state (states_csv_row(), HistorySampler); HistoryComparer is
// compare_history() fed the replay's rows one at a time, holding only the golden file.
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

/// states_csv() and history_csv() a row at a time: the header lines (with their newline), and
/// a state's row appended to `out` (with its newline).
[[nodiscard]] std::string_view states_csv_header();
[[nodiscard]] std::string_view history_csv_header();
void append_states_csv_row(std::string& out, const StateRecord& r);
void append_history_csv_row(std::string& out, const StateRecord& r);

/// Which states make history_csv()'s rows (the first at or after each multiple of the
/// interval), fed the states in order.
class HistorySampler {
 public:
  explicit HistorySampler(double interval_s) : interval_s_(interval_s) {}
  /// Whether `r` (the next state) is a row of the history.
  [[nodiscard]] bool take(const StateRecord& r);

 private:
  double interval_s_;
  double next_ = 0.0;
};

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

/// compare_history() with the replay's history fed row by row (after its header) as the
/// replay makes it: the same verdict and message, without holding the replay's history.
class HistoryComparer {
 public:
  /// `golden_csv` is kept (a copy).
  explicit HistoryComparer(std::string golden_csv, const HistoryTolerance& tolerance = {});
  /// One row of the replay's history, without its newline.
  void row(std::string_view actual_row);
  /// After the last row.
  [[nodiscard]] HistoryDiff finish() const;
  /// Whether the golden file starts with the history's header (else finish() says so).
  [[nodiscard]] bool golden_is_history() const { return golden_ok_; }

 private:
  std::string golden_;
  std::vector<std::string_view> lines_;  ///< of golden_
  HistoryTolerance tolerance_;
  HistoryDiff diff_;
  std::size_t rows_ = 0;  ///< the replay's rows so far
  bool done_ = false;     ///< a difference found (or a bad golden file): the rest is not read
  bool golden_ok_ = true;
};

}  // namespace gimbal::replay
