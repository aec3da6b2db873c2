// DtgDriver: the two-axis DTG's SPI front end as a non-blocking state machine
// (docs/drivers/dtg.md; frame in docs/protocols/dtg-spi.md).
//
//   reset -> reset wait -> configure (id, ODR, filter) -> verify (read back) -> self-test
//         -> start run -> run
//
// Contract:
// - The driver takes a hal::SpiDevice& and never builds it; the device outlives the driver.
// - poll(now_ns) does at most one SPI transfer and never waits; now_ns is monotonic (the
//   caller's clock: the driver reads none). In run, call it once per sample period, after
//   the device's data-ready, so that each call reads a new sample.
// - poll() returns a DtgSample. valid == false means "no new sample from this call" (not
//   running yet, or the frame was rejected); its data fields are then zero. A rejected frame
//   never changes last_good().
// - Faults are counted in health() by kind. In run, max_consecutive_faults rejected frames in
//   a row send the driver back to reset; any fault during start-up does so at once. It then
//   recovers by itself (health().resets counts the recoveries).
// - Sample axes: y = q_m, z = r_m (the DTG's two input axes on the elevation frame m).
//   [dtheta_y, dtheta_z] = correction * scale * [raw_y, raw_z] with correction a 2x2
//   misalignment / scale-factor matrix from the config (row-major, identity by default).
#pragma once

#include <array>
#include <cstdint>

#include "gimbal/drivers/dtg/dtg_frame.hpp"
#include "gimbal/hal/spi_device.hpp"

namespace gimbal::drivers::dtg {

struct DtgDriverConfig {
  std::uint32_t spi_clock_hz = 4'000'000;  ///< within [kSpiClockMinHz, kSpiClockMaxHz]
  Odr odr = Odr::k2000Hz;
  Filter filter = Filter::k500Hz;
  /// Row-major 2x2 applied to the scaled increments [y, z] (misalignment, scale-factor trim).
  std::array<double, 4> correction = {1.0, 0.0, 0.0, 1.0};
  std::uint32_t max_consecutive_faults = 5;         ///< in run; >= 1
  std::uint64_t reset_delay_ns = 1'000'000;         ///< spec t_reset: 1 ms
  std::uint64_t self_test_timeout_ns = 50'000'000;  ///< spec: self-test ends within 20 ms
  std::uint64_t start_timeout_ns = 20'000'000;      ///< RUN set -> first valid sample
};

enum class DtgState : std::uint8_t {
  kReset,
  kResetWait,
  kReadId,
  kWriteOdr,
  kWriteFilter,
  kVerifyOdr,
  kVerifyFilter,
  kStartSelfTest,
  kSelfTest,
  kStartRun,
  kStart,
  kRun,
};

[[nodiscard]] const char* to_string(DtgState s);

/// Health counters (monotonic, never reset by the driver), for the firmware's health monitor.
struct DtgHealth {
  std::uint32_t good_samples = 0;
  // Frame-level faults (each rejects the frame).
  std::uint32_t bus_errors = 0;  ///< hal transfer() or configure() failed
  std::uint32_t all_zero_frames = 0;
  std::uint32_t all_one_frames = 0;
  std::uint32_t crc_errors = 0;
  std::uint32_t marker_errors = 0;  ///< CRC right, status bits 12..15 wrong
  // Sample-level faults (CRC right; the status or the counter rejects the sample).
  std::uint32_t repeated_samples = 0;  ///< counter did not advance
  std::uint32_t not_ready = 0;         ///< DATA_VALID clear in run
  std::uint32_t over_range = 0;        ///< OVER_RANGE_Y or _Z
  std::uint32_t temperature_faults = 0;
  std::uint32_t self_test_failures = 0;  ///< at self-test, or SELF_TEST_FAIL in run
  std::uint32_t config_mismatches = 0;   ///< CONFIG_MISMATCH set by the device
  // Counted, the sample is kept.
  std::uint32_t skipped_samples = 0;  ///< samples missing from counter gaps (sum of gaps)
  std::uint32_t command_errors = 0;   ///< CMD_ERROR, or a reply that does not echo our command
  // Start-up and recovery.
  std::uint32_t init_failures = 0;       ///< start-up step failed (wrong id, read-back, reply)
  std::uint32_t timeouts = 0;            ///< self-test or start did not end in time
  std::uint32_t resets = 0;              ///< times the driver went back to reset after a fault
  std::uint32_t consecutive_faults = 0;  ///< current run of rejected frames

  /// The frames and samples rejected for a fault (frame-level and sample-level counts): what
  /// the health monitor watches grow.
  [[nodiscard]] std::uint64_t rejected_total() const {
    return static_cast<std::uint64_t>(bus_errors) + all_zero_frames + all_one_frames + crc_errors +
           marker_errors + repeated_samples + not_ready + over_range + temperature_faults +
           self_test_failures + config_mismatches;
  }
};

struct DtgSample {
  std::uint64_t time_ns = 0;  ///< now_ns of the poll that read the frame
  std::uint16_t counter = 0;
  double dtheta_y_rad = 0.0;  ///< angle increment about y of m over one sample period
  double dtheta_z_rad = 0.0;
  double rate_y_rad_s = 0.0;  ///< dtheta / nominal sample period
  double rate_z_rad_s = 0.0;
  double temperature_c = 0.0;
  std::uint16_t samples_lost = 0;  ///< counter gap before this sample (0 normally)
  bool valid = false;
};

class DtgDriver {
 public:
  /// The config must be valid (valid_config()); an invalid one is a programmer error and
  /// the driver then stays in reset without touching the bus.
  DtgDriver(hal::SpiDevice& spi, const DtgDriverConfig& config);

  [[nodiscard]] static bool valid_config(const DtgDriverConfig& config);

  /// One step: at most one transfer. See the contract above.
  [[nodiscard]] DtgSample poll(std::uint64_t now_ns);

  [[nodiscard]] DtgState state() const { return state_; }
  [[nodiscard]] bool running() const { return state_ == DtgState::kRun; }
  [[nodiscard]] const DtgHealth& health() const { return health_; }
  [[nodiscard]] const DtgSample& last_good() const { return last_good_; }
  [[nodiscard]] const DtgDriverConfig& config() const { return config_; }

 private:
  struct Reply {
    bool check = false;  ///< false: do not check the reply fields (after a reset)
    Cmd cmd = Cmd::kNop;
    std::uint8_t reg = 0;
    bool check_value = false;
    std::uint16_t value = 0;
  };

  [[nodiscard]] Command command_for(DtgState s) const;
  [[nodiscard]] Reply reply_for(const Command& c) const;
  [[nodiscard]] bool reply_matches(const DataFrame& f) const;
  [[nodiscard]] bool count_frame_fault(FrameCheck check);
  [[nodiscard]] bool count_sample_fault(const DataFrame& f);
  [[nodiscard]] DtgSample make_sample(const DataFrame& f, std::uint64_t now_ns) const;
  void init_fault(bool is_timeout);
  void run_fault();
  void go_reset();
  [[nodiscard]] DtgSample step(std::uint64_t now_ns, const DataFrame& f, bool frame_ok);

  hal::SpiDevice& spi_;
  DtgDriverConfig config_;
  bool config_ok_ = false;
  DtgState state_ = DtgState::kReset;
  DtgHealth health_{};
  DtgSample last_good_{};
  Reply expected_{};
  std::uint64_t deadline_ns_ = 0;
  std::uint16_t last_counter_ = 0;
};

}  // namespace gimbal::drivers::dtg
