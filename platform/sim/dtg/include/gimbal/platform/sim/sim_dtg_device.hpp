// SimDtgDevice: the two-axis DTG of docs/protocols/dtg-spi.md, simulated at byte level.
//
// Bus face (hal::SpiDevice): every transfer answers with a real data frame (status, counter,
// increments, temperature, reply to the previous command, CRC) and executes the command
// clocked in, exactly as the spec says. Physics face: advance(dt_ns, w_m_0_m) moves the
// device's time on with the true inertial rate of m held over dt; every ODR period it makes
// one sample from the rate's mean over the period through sim::DtgModel (bias, Gauss-Markov
// drift, angle random walk, scale-factor error; set DtgConfig::quantization_rad_s to 0, the
// frame's LSB quantizes), integrated into an angle increment whose rounding residual is
// carried to the next sample (so the sum of increments never drifts from the measured angle
// by more than one LSB). The anti-alias filter is not modelled.
//
// Checks (fail loudly): SPI mode 3 and a clock in [1, 8] MHz at configure(); at RUN, the ODR
// register equal to the ODR this simulation samples at and a filter bandwidth of at most
// ODR / 4; well-formed commands. A violation is recorded in errors(), sets CONFIG_MISMATCH
// (or CMD_ERROR for a bad command) and the device then never sets DATA_VALID (its increments
// read zero) until the cause is gone (SPI reconfigured, or reset and reconfigured).
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "gimbal/drivers/dtg/dtg_frame.hpp"
#include "gimbal/hal/spi_device.hpp"
#include "gimbal/scenario/random.hpp"
#include "gimbal/scenario/sensors/dtg_model.hpp"

namespace gimbal::sim {

struct SimDtgConfig {
  drivers::dtg::Odr odr = drivers::dtg::Odr::k2000Hz;  ///< the rate this simulation samples at
  gimbal::sim::DtgConfig errors{};                     ///< quantization_rad_s must be 0
  std::uint64_t seed = 1;
  double range_rad_s = 8.0;  ///< measuring range per axis; beyond it: OVER_RANGE, clipped
  /// The temperature the frames report; unset: the DtgModel's warm-up (errors.temperature_*).
  std::optional<double> temperature_c;
  std::uint64_t self_test_duration_ns = 10'000'000;
};

enum class SimDtgErrorKind : std::uint8_t {
  kSpiMode,        ///< configure() with a mode other than 3
  kSpiClock,       ///< configure() with a clock outside [1, 8] MHz
  kFrameLength,    ///< a transfer that is not 20 bytes
  kBadCommand,     ///< command frame with a bad CRC, all 0x00 / 0xFF, or unknown command
  kBadRegister,    ///< read/write of a missing register, bad value, or write while running
  kOdrMismatch,    ///< RUN with an ODR other than the simulation's
  kFilterTooWide,  ///< RUN with a filter bandwidth above ODR / 4
  kSimConfig,      ///< the SimDtgConfig itself is unusable (quantization_rad_s != 0)
};

struct SimDtgError {
  SimDtgErrorKind kind;
  std::string message;
};

/// What the device sent (the truth a fault soak checks the firmware against). A faulted frame
/// is one a correct driver must reject: one an injection or the stuck line made (CRC, glitch,
/// all-zero, all-one, repeat, stuck) whose bytes fail the frame checks or repeat the previous
/// counter (a glitch whose random bytes pass as a new sample is not counted), and, in RUN, a
/// genuine frame without a usable new sample (OVER_RANGE: the true rate beyond the range;
/// DATA_VALID clear before the first sample). A dropped sample (kDropSample) is no faulted
/// frame: its frame is good, the counter skips.
struct SimDtgStats {
  std::uint64_t frames = 0;               ///< 20-byte transfers answered
  std::uint64_t faulted_frames = 0;       ///< of which faulted
  std::uint32_t consecutive_faulted = 0;  ///< the faulted frames in a row up to the last one
  std::uint64_t dropped_samples = 0;      ///< counter steps skipped by kDropSample
};

/// Fault injection: each applies to the next `frames` data frames the device sends.
enum class SimDtgInjection : std::uint8_t {
  kCorruptCrc,  ///< one bit of the CRC flipped
  kGlitch,      ///< 20 random bytes instead of the frame
  kAllZero,     ///< MISO stuck low
  kAllOne,      ///< MISO floating high
  kRepeat,      ///< the previous frame's bytes again (the device failed to latch)
  kDropSample,  ///< the device loses a sample: its counter skips one (applies per sample)
};

class SimDtgDevice final : public hal::SpiDevice {
 public:
  explicit SimDtgDevice(const SimDtgConfig& config);

  // Physics face.
  /// Advances the device's time by dt_ns with the true rate w_m_0_m (rad/s, in m) held.
  void advance(std::uint64_t dt_ns, const Eigen::Vector3d& w_m_0_m_rad_s);
  [[nodiscard]] std::uint64_t time_ns() const { return time_ns_; }
  [[nodiscard]] std::uint64_t period_ns() const { return period_ns_; }
  /// From now on the frames report t (a test's fault), not the model's warm-up.
  void set_temperature_c(double t) { temperature_override_ = t; }

  // Test face.
  void inject(SimDtgInjection kind, int frames = 1);
  /// While stuck, every transfer returns the bytes of the last frame sent before.
  void set_stuck(bool stuck) { stuck_ = stuck; }
  /// The next self-test fails (SELF_TEST_FAIL set until reset).
  void fail_next_self_test(bool fail) { fail_self_test_ = fail; }
  /// Sets the sample counter (to test the 0xFFFF -> 0 wrap end to end).
  void preset_counter(std::uint16_t counter) { counter_ = counter; }
  [[nodiscard]] const std::vector<SimDtgError>& errors() const { return errors_; }
  [[nodiscard]] bool has_error(SimDtgErrorKind kind) const;
  [[nodiscard]] bool running() const { return running_; }
  [[nodiscard]] bool config_mismatch() const { return spi_bad_ || regs_bad_ || sim_config_bad_; }
  [[nodiscard]] std::uint16_t counter() const { return counter_; }
  [[nodiscard]] const SimDtgStats& stats() const { return stats_; }
  /// Injected frames and samples not yet spent (stuck counts as one while set).
  [[nodiscard]] int pending_injections() const;
  /// The measured rate of the last sample (DtgModel output, before quantization), [y, z].
  [[nodiscard]] Eigen::Vector2d last_measured_rate_rad_s() const { return last_measured_; }
  [[nodiscard]] const gimbal::sim::DtgModel& model() const { return model_; }

 private:
  hal::Status DoConfigure(const hal::SpiConfig& config) override;
  hal::Status DoTransfer(std::span<const std::uint8_t> tx, std::span<std::uint8_t> rx) override;

  void fail(SimDtgErrorKind kind, std::string message);
  void make_sample();
  void build_frame(std::span<std::uint8_t, drivers::dtg::kFrameBytes> out);
  void execute(std::span<const std::uint8_t, drivers::dtg::kFrameBytes> tx);
  void check_run_config();
  void reset_registers();

  SimDtgConfig config_;
  gimbal::sim::DtgModel model_;
  gimbal::sim::Rng glitch_rng_;
  std::uint64_t period_ns_;
  std::uint64_t time_ns_ = 0;
  std::uint64_t phase_ns_ = 0;
  Eigen::Vector2d angle_acc_rad_ = Eigen::Vector2d::Zero();  ///< true angle in this period
  Eigen::Vector2d residual_lsb_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d last_measured_ = Eigen::Vector2d::Zero();
  std::optional<double> temperature_override_;

  // Registers and state.
  std::uint16_t odr_reg_ = 1;
  std::uint16_t filter_reg_ = 0;
  bool running_ = false;
  bool self_test_active_ = false;
  bool self_test_failed_ = false;
  bool fail_self_test_ = false;
  std::uint64_t self_test_end_ns_ = 0;
  bool spi_bad_ = false;
  bool regs_bad_ = false;
  bool sim_config_bad_ = false;
  bool command_error_ = false;
  drivers::dtg::DataFrame reply_{};  ///< only the reply_* fields are used

  // Latched sample.
  bool sample_valid_ = false;
  std::uint16_t counter_ = 0;
  std::int32_t dtheta_lsb_[2] = {0, 0};
  bool over_range_[2] = {false, false};

  // Faults.
  std::array<int, 6> pending_{};
  bool stuck_ = false;
  SimDtgStats stats_{};
  std::array<std::uint8_t, drivers::dtg::kFrameBytes> last_frame_{};
  std::uint16_t last_intact_counter_ = 0;  ///< the counter of the last frame sent with a good CRC
  std::vector<SimDtgError> errors_;
};

}  // namespace gimbal::sim
