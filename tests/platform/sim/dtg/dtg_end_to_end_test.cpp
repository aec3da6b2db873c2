// DtgDriver against SimDtgDevice, end to end: the decoded increments equal the true rate
// times dt plus DtgModel's errors within the quantization; injected faults are counted and
// survived; a wrong SPI mode or register set-up is refused loudly and never yields data.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>

#include "gimbal/drivers/dtg/dtg_driver.hpp"
#include "gimbal/platform/sim/sim_dtg_device.hpp"
#include "gimbal/scenario/sensors/dtg_model.hpp"

namespace gimbal::sim {
namespace {

namespace dtg = drivers::dtg;
using dtg::DtgDriver;
using dtg::DtgDriverConfig;
using dtg::DtgSample;
using dtg::DtgState;

constexpr double kLsb = dtg::kDthetaRadPerLsb;

Eigen::Vector3d true_rate(double t_s) {
  const double two_pi = 2.0 * std::numbers::pi;
  return {0.1, 0.3 * std::sin(two_pi * 2.0 * t_s), -0.2 * std::cos(two_pi * 3.0 * t_s) + 0.05};
}

/// A board whose SPI set-up overrides what the driver asks for (a platform bug).
class MisconfiguredBus final : public hal::SpiDevice {
 public:
  MisconfiguredBus(hal::SpiDevice& inner, std::uint8_t mode, std::uint32_t clock_hz)
      : inner_(inner), mode_(mode), clock_hz_(clock_hz) {}

 private:
  hal::Status DoConfigure(const hal::SpiConfig& c) override {
    return inner_.configure(hal::SpiConfig{mode_, clock_hz_, c.bits_per_word});
  }
  hal::Status DoTransfer(std::span<const std::uint8_t> tx, std::span<std::uint8_t> rx) override {
    return inner_.transfer(tx, rx);
  }
  hal::SpiDevice& inner_;
  std::uint8_t mode_;
  std::uint32_t clock_hz_;
};

/// The simulation loop: advance the device by one period, then poll the driver.
struct Loop {
  Loop(const SimDtgConfig& dev_config, const DtgDriverConfig& drv_config,
       hal::SpiDevice* bus = nullptr)
      : dev(dev_config), driver(bus != nullptr ? *bus : dev, drv_config) {}
  DtgSample tick() {
    w = true_rate(static_cast<double>(t_ns) * 1e-9);
    dev.advance(dev.period_ns(), w);
    t_ns += dev.period_ns();
    return driver.poll(t_ns);
  }
  int until_run(int max_ticks) {
    for (int i = 0; i < max_ticks; ++i) {
      if (tick().valid && driver.running()) {
        return i;
      }
    }
    return -1;
  }
  SimDtgDevice dev;
  DtgDriver driver;
  std::uint64_t t_ns = 0;
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
};

TEST(DtgEndToEnd, IncrementsEqualTheModelsReadingTimesDtWithinOneLsb) {
  SimDtgConfig config;
  config.seed = 42;
  Loop loop(config, DtgDriverConfig{});
  const double dt = static_cast<double>(loop.dev.period_ns()) * 1e-9;
  gimbal::sim::DtgModel twin(config.errors, dt, config.seed);  // same streams as the device
  int valid = 0;
  for (int i = 0; i < 4000; ++i) {
    const DtgSample s = loop.tick();
    const gimbal::sim::DtgReading y = twin.measure(loop.w);
    if (!s.valid) {
      continue;
    }
    ++valid;
    EXPECT_NEAR(s.dtheta_y_rad, y.q_m_rad_s * dt, 1.0 * kLsb + 1e-15) << "tick " << i;
    EXPECT_NEAR(s.dtheta_z_rad, y.r_m_rad_s * dt, 1.0 * kLsb + 1e-15) << "tick " << i;
  }
  EXPECT_GT(valid, 3900);
  EXPECT_EQ(loop.driver.health().resets, 0U);
  EXPECT_EQ(loop.driver.health().skipped_samples, 0U);
  EXPECT_TRUE(loop.dev.errors().empty());
}

TEST(DtgEndToEnd, CorrectionMatrixRemovesTheScaleErrorAndNoAngleIsLost) {
  SimDtgConfig config;
  config.errors.fixed_bias_rad_s = Eigen::Vector2d(2e-4, -3e-4);
  config.errors.bias_instability_rad_s = 0.0;
  config.errors.arw_rad_sqrt_s = 0.0;
  config.errors.scale_factor_error = Eigen::Vector2d(1e-3, -2e-3);
  DtgDriverConfig drv;
  drv.correction = {1.0 / 1.001, 0.0, 0.0, 1.0 / 0.998};
  Loop loop(config, drv);
  ASSERT_GE(loop.until_run(200), 0);
  const double dt = static_cast<double>(loop.dev.period_ns()) * 1e-9;
  double sum_y = 0.0;
  double sum_true_y = 0.0;
  for (int i = 0; i < 4000; ++i) {
    const DtgSample s = loop.tick();
    ASSERT_TRUE(s.valid);
    const double expect_y = (loop.w[1] + 2e-4 / 1.001) * dt;
    const double expect_z = (loop.w[2] - 3e-4 / 0.998) * dt;
    EXPECT_NEAR(s.dtheta_y_rad, expect_y, 1.01 * kLsb);
    EXPECT_NEAR(s.dtheta_z_rad, expect_z, 1.01 * kLsb);
    sum_y += s.dtheta_y_rad;
    sum_true_y += expect_y;
  }
  // The device carries its rounding residual: the summed angle stays within one LSB (plus
  // the double rounding of 4000 additions).
  EXPECT_NEAR(sum_y, sum_true_y, 1.01 * kLsb + 1e-12);
}

TEST(DtgEndToEnd, InjectedFaultsAreCountedAndTheDriverStaysInRun) {
  Loop loop(SimDtgConfig{}, DtgDriverConfig{});
  ASSERT_GE(loop.until_run(200), 0);
  const std::uint32_t good0 = loop.driver.health().good_samples;
  const SimDtgInjection kinds[] = {SimDtgInjection::kCorruptCrc, SimDtgInjection::kGlitch,
                                   SimDtgInjection::kAllZero,    SimDtgInjection::kAllOne,
                                   SimDtgInjection::kRepeat,     SimDtgInjection::kDropSample};
  int invalid = 0;
  for (SimDtgInjection k : kinds) {
    loop.dev.inject(k);
    for (int i = 0; i < 10; ++i) {
      invalid += loop.tick().valid ? 0 : 1;
    }
  }
  const dtg::DtgHealth& h = loop.driver.health();
  EXPECT_EQ(h.crc_errors + h.marker_errors, 2U);  // corrupt CRC and the glitch
  EXPECT_EQ(h.all_zero_frames, 1U);
  EXPECT_EQ(h.all_one_frames, 1U);
  EXPECT_EQ(h.repeated_samples, 1U);
  EXPECT_EQ(h.skipped_samples, 6U);  // one sample lost behind each of the six
  EXPECT_EQ(invalid, 5);             // a dropped sample leaves the next one valid
  EXPECT_EQ(h.good_samples - good0, 55U);
  EXPECT_EQ(h.resets, 0U);
  EXPECT_EQ(loop.driver.state(), DtgState::kRun);
}

TEST(DtgEndToEnd, StuckDeviceIsResetAndRecovered) {
  Loop loop(SimDtgConfig{}, DtgDriverConfig{});
  ASSERT_GE(loop.until_run(200), 0);
  loop.dev.set_stuck(true);
  for (int i = 0; i < 20; ++i) {
    EXPECT_FALSE(loop.tick().valid);
  }
  EXPECT_GE(loop.driver.health().repeated_samples, 5U);
  EXPECT_GE(loop.driver.health().resets, 1U);
  EXPECT_NE(loop.driver.state(), DtgState::kRun);
  loop.dev.set_stuck(false);
  EXPECT_GE(loop.until_run(400), 0);
}

TEST(DtgEndToEnd, CounterWrapsWithoutFaults) {
  Loop loop(SimDtgConfig{}, DtgDriverConfig{});
  ASSERT_GE(loop.until_run(200), 0);
  loop.dev.preset_counter(static_cast<std::uint16_t>(loop.dev.counter() + 0xFFF0U));
  ASSERT_TRUE(loop.tick().valid);  // a gap of 0xFFF0 samples, counted once
  const std::uint32_t skipped = loop.driver.health().skipped_samples;
  EXPECT_EQ(skipped, 0xFFF0U);
  bool wrapped = false;
  for (int i = 0; i < 40; ++i) {
    const DtgSample s = loop.tick();
    ASSERT_TRUE(s.valid);
    wrapped = wrapped || s.counter == 0;
  }
  EXPECT_TRUE(wrapped);
  EXPECT_EQ(loop.driver.health().skipped_samples, skipped);
}

TEST(DtgEndToEnd, OverRangeAndTemperatureFaultsRejectSamples) {
  Loop loop(SimDtgConfig{}, DtgDriverConfig{});
  ASSERT_GE(loop.until_run(200), 0);
  loop.dev.set_temperature_c(90.0);
  EXPECT_FALSE(loop.tick().valid);
  EXPECT_FALSE(loop.tick().valid);
  loop.dev.set_temperature_c(25.0);
  EXPECT_TRUE(loop.tick().valid);
  EXPECT_EQ(loop.driver.health().temperature_faults, 2U);
  loop.dev.advance(loop.dev.period_ns(), Eigen::Vector3d(0.0, 9.0, 0.0));  // beyond 8 rad/s
  loop.t_ns += loop.dev.period_ns();
  EXPECT_FALSE(loop.driver.poll(loop.t_ns).valid);
  EXPECT_EQ(loop.driver.health().over_range, 1U);
  EXPECT_TRUE(loop.tick().valid);
}

TEST(DtgEndToEnd, WrongSpiModeIsRefusedLoudly) {
  SimDtgDevice dev(SimDtgConfig{});
  MisconfiguredBus bus(dev, 0, 4'000'000);
  DtgDriver driver(bus, DtgDriverConfig{});
  std::uint64_t t = 0;
  for (int i = 0; i < 400; ++i) {
    dev.advance(dev.period_ns(), Eigen::Vector3d(0.0, 0.1, 0.1));
    t += dev.period_ns();
    EXPECT_FALSE(driver.poll(t).valid);
  }
  ASSERT_TRUE(dev.has_error(SimDtgErrorKind::kSpiMode));
  EXPECT_NE(dev.errors().front().message.find("needs mode 3"), std::string::npos);
  EXPECT_GT(driver.health().config_mismatches, 0U);
  EXPECT_GT(driver.health().resets, 0U);
  EXPECT_EQ(driver.health().good_samples, 0U);
}

TEST(DtgEndToEnd, WrongRegisterSetUpIsRefusedLoudly) {
  struct Case {
    dtg::Odr odr;
    dtg::Filter filter;
    SimDtgErrorKind error;
  };
  for (const Case& c :
       {Case{dtg::Odr::k1000Hz, dtg::Filter::k250Hz, SimDtgErrorKind::kOdrMismatch},
        Case{dtg::Odr::k2000Hz, dtg::Filter::k1000Hz, SimDtgErrorKind::kFilterTooWide}}) {
    DtgDriverConfig drv;
    drv.odr = c.odr;
    drv.filter = c.filter;
    Loop loop(SimDtgConfig{}, drv);
    EXPECT_LT(loop.until_run(400), 0);
    EXPECT_TRUE(loop.dev.has_error(c.error));
    EXPECT_GT(loop.driver.health().config_mismatches, 0U);
    EXPECT_EQ(loop.driver.health().good_samples, 0U);
  }
}

TEST(DtgEndToEnd, SelfTestFailureKeepsTheDriverOutOfRunUntilItPasses) {
  Loop loop(SimDtgConfig{}, DtgDriverConfig{});
  loop.dev.fail_next_self_test(true);
  EXPECT_LT(loop.until_run(200), 0);
  EXPECT_GT(loop.driver.health().self_test_failures, 0U);
  loop.dev.fail_next_self_test(false);
  EXPECT_GE(loop.until_run(200), 0);
}

}  // namespace
}  // namespace gimbal::sim
