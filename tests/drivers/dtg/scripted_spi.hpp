// A scripted hal::SpiDevice for the DTG driver tests: each transfer must write exactly the
// bytes the script expects (a mismatch fails the test) and gets the scripted reply (or a
// scripted bus error). Plus helpers that build frames and the healthy start-up script.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <deque>
#include <vector>

#include "gimbal/drivers/dtg/dtg_driver.hpp"
#include "gimbal/drivers/dtg/dtg_frame.hpp"
#include "gimbal/hal/spi_device.hpp"

namespace gimbal::drivers::dtg::testing {

using Bytes = std::array<std::uint8_t, kFrameBytes>;

struct Transaction {
  Bytes tx{};
  Bytes rx{};
  bool bus_error = false;
};

class ScriptedSpi final : public hal::SpiDevice {
 public:
  ScriptedSpi() = default;
  ScriptedSpi(const ScriptedSpi&) = delete;
  ScriptedSpi& operator=(const ScriptedSpi&) = delete;
  /// A script the driver did not play to its end is a failure of the test that wrote it: the
  /// driver stopped short of what the test says it does.
  ~ScriptedSpi() override {
    EXPECT_TRUE(script_.empty()) << script_.size() << " scripted transfer(s) left unused";
  }
  void expect(const Transaction& t) { script_.push_back(t); }
  [[nodiscard]] bool done() const { return script_.empty(); }
  [[nodiscard]] std::size_t transfers() const { return transfers_; }
  std::vector<hal::SpiConfig> configs;

 private:
  hal::Status DoConfigure(const hal::SpiConfig& c) override {
    configs.push_back(c);
    return {};
  }
  hal::Status DoTransfer(std::span<const std::uint8_t> tx, std::span<std::uint8_t> rx) override {
    ++transfers_;
    if (script_.empty()) {
      ADD_FAILURE() << "unscripted transfer";
      return std::unexpected(hal::Error::kIo);
    }
    const Transaction t = script_.front();
    script_.pop_front();
    EXPECT_EQ(std::vector<std::uint8_t>(tx.begin(), tx.end()),
              std::vector<std::uint8_t>(t.tx.begin(), t.tx.end()))
        << "transfer " << transfers_;
    if (t.bus_error) {
      return std::unexpected(hal::Error::kIo);
    }
    std::copy(t.rx.begin(), t.rx.end(), rx.begin());
    return {};
  }

  std::deque<Transaction> script_;
  std::size_t transfers_ = 0;
};

inline Bytes command(Cmd cmd, Reg reg = Reg::kWhoAmI, std::uint16_t value = 0) {
  Bytes b{};
  encode_command(Command{cmd, static_cast<std::uint8_t>(reg), value}, b);
  return b;
}
inline Bytes nop() { return command(Cmd::kNop); }

inline DataFrame reply(Cmd cmd, Reg reg, std::uint16_t value, std::uint16_t status_bits = 0) {
  DataFrame f;
  f.status = static_cast<std::uint16_t>(status::kMarker | status_bits);
  f.reply_cmd = static_cast<std::uint8_t>(cmd);
  f.reply_reg = static_cast<std::uint8_t>(reg);
  f.reply_value = value;
  return f;
}

inline Bytes bytes(const DataFrame& f) {
  Bytes b{};
  encode_data_frame(f, b);
  return b;
}

/// A run-mode frame answering a NOP.
inline DataFrame sample(std::uint16_t counter, std::int32_t y = 0, std::int32_t z = 0,
                        std::uint16_t extra_status = 0) {
  DataFrame f =
      reply(Cmd::kNop, Reg::kWhoAmI, 0,
            static_cast<std::uint16_t>(status::kRunning | status::kDataValid | extra_status));
  f.counter = counter;
  f.dtheta_y_lsb = y;
  f.dtheta_z_lsb = z;
  f.temperature_lsb = 3264;  // 25.5 degC
  return f;
}

/// Scripts the healthy start-up for the default config and polls through it, from t0_ns,
/// one poll per 0.5 ms; returns the time of the last poll. The last reply is the first
/// sample (counter first_counter). Checks that the driver reached run.
inline std::uint64_t start_up(ScriptedSpi& spi, DtgDriver& driver, std::uint64_t t0_ns,
                              std::uint16_t first_counter) {
  const auto& c = driver.config();
  const auto odr = static_cast<std::uint16_t>(c.odr);
  const auto filter = static_cast<std::uint16_t>(c.filter);
  DataFrame first = sample(first_counter);
  first.reply_cmd = static_cast<std::uint8_t>(Cmd::kWriteReg);
  first.reply_reg = static_cast<std::uint8_t>(Reg::kCtrl);
  first.reply_value = kCtrlRun;
  const std::vector<Transaction> script = {
      {command(Cmd::kReset, Reg::kWhoAmI, kResetKey), Bytes{}},
      {command(Cmd::kReadReg, Reg::kWhoAmI), bytes(reply(Cmd::kReset, Reg::kWhoAmI, kResetKey))},
      {command(Cmd::kWriteReg, Reg::kOdr, odr),
       bytes(reply(Cmd::kReadReg, Reg::kWhoAmI, kWhoAmIValue))},
      {command(Cmd::kWriteReg, Reg::kFilter, filter), bytes(reply(Cmd::kWriteReg, Reg::kOdr, odr))},
      {command(Cmd::kReadReg, Reg::kOdr), bytes(reply(Cmd::kWriteReg, Reg::kFilter, filter))},
      {command(Cmd::kReadReg, Reg::kFilter), bytes(reply(Cmd::kReadReg, Reg::kOdr, odr))},
      {command(Cmd::kWriteReg, Reg::kCtrl, kCtrlSelfTest),
       bytes(reply(Cmd::kReadReg, Reg::kFilter, filter))},
      {nop(), bytes(reply(Cmd::kWriteReg, Reg::kCtrl, kCtrlSelfTest, status::kSelfTestActive))},
      {nop(), bytes(reply(Cmd::kNop, Reg::kWhoAmI, 0))},
      {command(Cmd::kWriteReg, Reg::kCtrl, kCtrlRun), bytes(reply(Cmd::kNop, Reg::kWhoAmI, 0))},
      {nop(), bytes(first)},
  };
  for (const Transaction& t : script) {
    spi.expect(t);
  }
  std::uint64_t t = t0_ns;
  EXPECT_FALSE(driver.poll(t).valid);  // reset
  t += 500'000;
  EXPECT_FALSE(driver.poll(t).valid);  // reset wait: 1 ms not over, no transfer
  t += 500'000;
  DtgSample s;
  for (std::size_t i = 1; i < script.size(); ++i, t += 500'000) {
    s = driver.poll(t);
  }
  t -= 500'000;
  EXPECT_TRUE(s.valid);
  EXPECT_EQ(driver.state(), DtgState::kRun);
  EXPECT_TRUE(spi.done());
  return t;
}

}  // namespace gimbal::drivers::dtg::testing
