// libFuzzer: the whole DTG driver (drivers/dtg DtgDriver) through hal::SpiDevice. A device
// whose every answer comes from the fuzz input is polled with an advancing clock through the
// start-up and run state machine, and the driver's contract (dtg_driver.hpp) is checked after
// every poll.
//
// Input: 2 header bytes (config), then one record per poll:
//   [dt][kind][payload]
//   dt:   bit 7 clear: (dt & 0x7F) * 25 us; set: (dt & 0x7F) * 1 ms (the timeouts).
//   kind: bits 0-1: 0 a frame from the device model below (CRC always right) with the
//                     record's changes; 1 20 raw bytes, CRC as they come; 2 20 raw bytes, CRC
//                     made right; 3 the transfer fails (and configure() too if bit 2).
//         model frames: bit 2 flip status bits 0..7 (one more byte), bits 3-4 counter step
//                     (1, 0, 2, or a raw u16), bit 5 raw increments (8 bytes), bit 6 raw
//                     temperature (2 bytes), bit 7 a raw reply (4 bytes) instead of the echo.
// The device model answers as the spec says (docs/protocols/dtg-spi.md): it executes the
// commands clocked in (reset, registers, self-test, run), echoes the previous command in the
// reply fields, sets DATA_VALID while running and counts samples, so the fuzzer starts from a
// device that brings the driver up and only has to find the departures from it.
// Header: byte 0 bits 0-1 ODR, 2-3 filter, 4-6 max_consecutive_faults - 1; byte 1 bit 0 a
// correction matrix from 4 more signed bytes (/64); byte 1 == 0xFF: an invalid config (the
// driver must then never touch the bus). At most 20 000 polls per input.
// GIMBAL_FUZZ_VERBOSE=1 prints what an input reached (polls, state, good samples, resets).
//
// Properties (abort on failure):
// - at most one transfer and one configure() per poll; configure() only from reset, with
//   mode 3, 8 bits and the configured clock; every command frame well formed, NOP in run;
// - a valid sample only from a transfer that succeeded, a frame with a good CRC and marker,
//   DATA_VALID set and no sample-error bit, in run (or the start -> run step); its fields are
//   the frame's (counter, correction * increments * scale, time = now) and last_good() is it;
//   an invalid sample is all zero and leaves last_good() as it was;
// - the counter never goes backwards: a valid sample's counter is the reference (the last
//   CRC-good frame in run) + samples_lost + 1, and skipped_samples grows by samples_lost;
// - health counters never decrease; consecutive_faults stays below max_consecutive_faults;
//   every return to reset counts in resets;
// - progress: in run every poll changes a counter; a start-up step leaves its state at once
//   (or counts a bus error in reset); a waiting state (reset wait, self-test, start) is left
//   by the first poll at or after its deadline.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "fuzz_input.hpp"
#include "gimbal/drivers/dtg/dtg_driver.hpp"
#include "gimbal/drivers/dtg/dtg_frame.hpp"
#include "gimbal/hal/spi_device.hpp"

namespace dtg = gimbal::drivers::dtg;
namespace hal = gimbal::hal;
using gimbal::fuzz::check;
using gimbal::fuzz::FuzzInput;

namespace {

using Frame = std::array<std::uint8_t, dtg::kFrameBytes>;

constexpr std::uint64_t kSelfTestNs = 5'000'000;  // the model's self-test duration

/// What the next poll's transfer answers, decoded from the input before the poll.
struct Plan {
  std::uint8_t kind = 0;
  std::uint8_t status_flips = 0;
  std::uint8_t counter_mode = 0;
  std::uint16_t raw_counter = 0;
  bool raw_increments = false;
  std::int32_t dtheta_y = 0;
  std::int32_t dtheta_z = 0;
  bool raw_temperature = false;
  std::int16_t temperature = 0;
  bool raw_reply = false;
  std::array<std::uint8_t, 4> reply{};
  Frame raw{};
  bool fail_configure = false;
};

Plan read_plan(FuzzInput& in) {
  Plan p;
  const std::uint8_t k = in.u8();
  p.kind = k & 3U;
  if (p.kind == 1 || p.kind == 2) {
    p.raw = in.bytes<dtg::kFrameBytes>();
    return p;
  }
  if (p.kind == 3) {
    p.fail_configure = (k & 4U) != 0;
    return p;
  }
  if ((k & 4U) != 0) {
    p.status_flips = in.u8();
  }
  p.counter_mode = (k >> 3U) & 3U;
  if (p.counter_mode == 3) {
    p.raw_counter = in.u16();
  }
  p.raw_increments = (k & 0x20U) != 0;
  if (p.raw_increments) {
    p.dtheta_y = static_cast<std::int32_t>(in.u32());
    p.dtheta_z = static_cast<std::int32_t>(in.u32());
  }
  p.raw_temperature = (k & 0x40U) != 0;
  if (p.raw_temperature) {
    p.temperature = static_cast<std::int16_t>(in.u16());
  }
  p.raw_reply = (k & 0x80U) != 0;
  if (p.raw_reply) {
    p.reply = in.bytes<4>();
  }
  return p;
}

/// The fuzzed device: a spec model whose answers the plan overrides; records what the driver
/// did in this poll.
class FuzzDtg final : public hal::SpiDevice {
 public:
  Plan plan;
  std::uint64_t now_ns = 0;
  // What the last poll did.
  int transfers = 0;
  int configures = 0;
  bool transfer_ok = false;
  Frame tx{};
  Frame rx{};
  hal::SpiConfig spi{};

  void begin_poll() {
    transfers = configures = 0;
    transfer_ok = false;
  }

 private:
  hal::Status DoConfigure(const hal::SpiConfig& c) override {
    ++configures;
    spi = c;
    if (plan.kind == 3 && plan.fail_configure) {
      return std::unexpected(hal::Error::kIo);
    }
    return {};
  }

  hal::Status DoTransfer(std::span<const std::uint8_t> t, std::span<std::uint8_t> r) override {
    ++transfers;
    check(t.size() == dtg::kFrameBytes && r.size() == dtg::kFrameBytes, "20-byte transfers");
    std::memcpy(tx.data(), t.data(), tx.size());
    if (plan.kind == 3) {
      execute();  // the command still reached the device; only the answer was lost
      return std::unexpected(hal::Error::kIo);
    }
    build_answer();
    execute();
    std::memcpy(r.data(), rx.data(), rx.size());
    transfer_ok = true;
    return {};
  }

  void build_answer() {
    if (plan.kind == 1 || plan.kind == 2) {
      rx = plan.raw;
      if (plan.kind == 2) {
        const std::uint16_t crc = dtg::crc16(std::span(rx).first<dtg::kDataCrcOffset>());
        rx[dtg::kDataCrcOffset] = static_cast<std::uint8_t>(crc >> 8U);
        rx[dtg::kDataCrcOffset + 1] = static_cast<std::uint8_t>(crc & 0xFFU);
      }
      return;
    }
    namespace st = dtg::status;
    const bool self_test = self_test_end_ns_ > now_ns;
    std::uint16_t s = st::kMarker;
    s |= running_ ? (st::kDataValid | st::kRunning) : 0U;
    s |= self_test ? st::kSelfTestActive : 0U;
    s |= command_error_ ? st::kCommandError : 0U;
    s = static_cast<std::uint16_t>(s ^ plan.status_flips);
    switch (plan.counter_mode) {
      case 0:
        counter_ = static_cast<std::uint16_t>(counter_ + (running_ ? 1U : 0U));
        break;
      case 1:
        break;
      case 2:
        counter_ = static_cast<std::uint16_t>(counter_ + 2U);
        break;
      default:
        counter_ = plan.raw_counter;
        break;
    }
    dtg::DataFrame f;
    f.status = s;
    f.counter = counter_;
    f.dtheta_y_lsb = plan.raw_increments ? plan.dtheta_y : (running_ ? 1000 : 0);
    f.dtheta_z_lsb = plan.raw_increments ? plan.dtheta_z : (running_ ? -1000 : 0);
    f.temperature_lsb = plan.raw_temperature ? plan.temperature : 25 * 128;
    if (plan.raw_reply) {
      f.reply_cmd = plan.reply[0];
      f.reply_reg = plan.reply[1];
      f.reply_value = static_cast<std::uint16_t>((plan.reply[2] << 8U) | plan.reply[3]);
    } else {
      f.reply_cmd = reply_.cmd;
      f.reply_reg = reply_.reg;
      f.reply_value = reply_.value;
    }
    dtg::encode_data_frame(f, rx);
  }

  struct Reply {
    std::uint8_t cmd = 0;
    std::uint8_t reg = 0;
    std::uint16_t value = 0;
  };

  /// The command clocked in: its effect, and the reply the next frame carries.
  void execute() {
    const dtg::DecodedCommand d = dtg::decode_command(tx);
    command_error_ = true;
    reply_ = Reply{};
    if (d.check != dtg::FrameCheck::kOk) {
      return;
    }
    const dtg::Command& c = d.command;
    const auto reg = static_cast<dtg::Reg>(c.reg);
    switch (c.cmd) {
      case dtg::Cmd::kNop:
        break;
      case dtg::Cmd::kReset:
        if (c.value != dtg::kResetKey) {
          return;
        }
        regs_ = {dtg::kWhoAmIValue, 1, 0, 0};
        running_ = false;
        self_test_end_ns_ = 0;
        counter_ = 0;
        break;
      case dtg::Cmd::kReadReg:
      case dtg::Cmd::kWriteReg:
        if (c.reg > 3) {
          return;
        }
        if (c.cmd == dtg::Cmd::kWriteReg) {
          if (reg == dtg::Reg::kWhoAmI) {
            return;
          }
          regs_[c.reg] = c.value;
          if (reg == dtg::Reg::kCtrl) {
            running_ = (c.value & dtg::kCtrlRun) != 0;
            self_test_end_ns_ = (c.value & dtg::kCtrlSelfTest) != 0 ? now_ns + kSelfTestNs : 0;
          }
        }
        break;
      default:
        return;
    }
    command_error_ = false;
    reply_.cmd = static_cast<std::uint8_t>(c.cmd);
    reply_.reg = c.reg;
    reply_.value = c.cmd == dtg::Cmd::kNop     ? 0
                   : c.cmd == dtg::Cmd::kReset ? dtg::kResetKey
                                               : regs_[c.reg];
  }

  std::array<std::uint16_t, 4> regs_ = {dtg::kWhoAmIValue, 1, 0, 0};
  bool running_ = false;
  bool command_error_ = false;
  std::uint64_t self_test_end_ns_ = 0;
  std::uint16_t counter_ = 0;
  Reply reply_{};
};

dtg::DtgDriverConfig read_config(FuzzInput& in, bool& valid) {
  dtg::DtgDriverConfig c;
  const std::uint8_t a = in.u8();
  const std::uint8_t b = in.u8();
  c.odr = static_cast<dtg::Odr>(a & 3U);
  c.filter = static_cast<dtg::Filter>((a >> 2U) & 3U);
  c.max_consecutive_faults = 1U + ((a >> 4U) & 7U);
  if ((b & 1U) != 0) {
    for (double& m : c.correction) {
      m = static_cast<double>(static_cast<std::int8_t>(in.u8())) / 64.0;
    }
  }
  if (b == 0xFF) {  // invalid configs, by the high bit of byte 0
    if ((a & 0x80U) != 0) {
      c.spi_clock_hz = 500'000;
    } else {
      c.max_consecutive_faults = 0;
    }
  }
  valid = dtg::DtgDriver::valid_config(c);
  return c;
}

/// Every counter of DtgHealth but consecutive_faults, in one array.
std::array<std::uint32_t, 17> counters_of(const dtg::DtgHealth& h) {
  return {h.good_samples,    h.bus_errors,         h.all_zero_frames,    h.all_one_frames,
          h.crc_errors,      h.marker_errors,      h.repeated_samples,   h.not_ready,
          h.over_range,      h.temperature_faults, h.self_test_failures, h.config_mismatches,
          h.skipped_samples, h.command_errors,     h.init_failures,      h.timeouts,
          h.resets};
}

std::uint64_t sum(const std::array<std::uint32_t, 17>& a) {
  std::uint64_t s = 0;
  for (std::uint32_t v : a) {
    s += v;
  }
  return s;
}

bool is_zero(const dtg::DtgSample& s) {
  return s.time_ns == 0 && s.counter == 0 && s.dtheta_y_rad == 0.0 && s.dtheta_z_rad == 0.0 &&
         s.rate_y_rad_s == 0.0 && s.rate_z_rad_s == 0.0 && s.temperature_c == 0.0 &&
         s.samples_lost == 0 && !s.valid;
}

bool same(const dtg::DtgSample& a, const dtg::DtgSample& b) {
  return a.time_ns == b.time_ns && a.counter == b.counter && a.dtheta_y_rad == b.dtheta_y_rad &&
         a.dtheta_z_rad == b.dtheta_z_rad && a.samples_lost == b.samples_lost && a.valid == b.valid;
}

/// Deadline of a waiting state, measured from the poll that entered it.
std::uint64_t wait_of(dtg::DtgState s, const dtg::DtgDriverConfig& c) {
  switch (s) {
    case dtg::DtgState::kResetWait:
      return c.reset_delay_ns;
    case dtg::DtgState::kSelfTest:
      return c.self_test_timeout_ns;
    case dtg::DtgState::kStart:
      return c.start_timeout_ns;
    default:
      return 0;
  }
}

void check_command(const Frame& tx, dtg::DtgState before) {
  const dtg::DecodedCommand d = dtg::decode_command(tx);
  check(d.check == dtg::FrameCheck::kOk, "every command frame has a good CRC");
  const dtg::Cmd c = d.command.cmd;
  check(c == dtg::Cmd::kNop || c == dtg::Cmd::kReadReg || c == dtg::Cmd::kWriteReg ||
            c == dtg::Cmd::kReset,
        "every command is a known one");
  if (before == dtg::DtgState::kRun) {
    check(c == dtg::Cmd::kNop, "only NOP in run");
  }
  if (before == dtg::DtgState::kReset) {
    check(c == dtg::Cmd::kReset && d.command.value == dtg::kResetKey, "reset sends RESET + key");
  }
  for (std::size_t i = dtg::kCommandBytes + 2; i < tx.size(); ++i) {
    check(tx[i] == 0, "command padding is zero");
  }
}

void check_valid_sample(const dtg::DtgSample& s, const FuzzDtg& dev, const dtg::DtgDriver& drv,
                        dtg::DtgState before, std::uint64_t now_ns) {
  check(dev.transfers == 1 && dev.transfer_ok, "a valid sample comes from a transfer that worked");
  check(dtg::check_data_frame(dev.rx) == dtg::FrameCheck::kOk,
        "a valid sample comes from a frame with a good CRC and marker");
  const dtg::DataFrame f = dtg::decode_data_frame(dev.rx);
  check((f.status & dtg::status::kDataValid) != 0 && (f.status & dtg::status::kSampleErrors) == 0,
        "a valid sample has DATA_VALID and no sample error");
  check(drv.state() == dtg::DtgState::kRun &&
            (before == dtg::DtgState::kRun || before == dtg::DtgState::kStart),
        "a valid sample only in run");
  check(s.counter == f.counter && s.time_ns == now_ns, "a valid sample is the frame's, now");
  const auto& m = drv.config().correction;
  const double y = dtg::dtheta_rad(f.dtheta_y_lsb);
  const double z = dtg::dtheta_rad(f.dtheta_z_lsb);
  check(s.dtheta_y_rad == m[0] * y + m[1] * z && s.dtheta_z_rad == m[2] * y + m[3] * z,
        "a valid sample's increments are correction * scale * the frame's");
  check(std::isfinite(s.rate_y_rad_s) && std::isfinite(s.rate_z_rad_s) &&
            std::isfinite(s.temperature_c),
        "a valid sample is finite");
  check(same(drv.last_good(), s), "last_good() is the last valid sample");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzInput in(data, size);
  bool config_valid = false;
  const dtg::DtgDriverConfig config = read_config(in, config_valid);
  FuzzDtg dev;
  dtg::DtgDriver drv(dev, config);

  std::uint64_t now_ns = 1'000'000'000;
  std::uint64_t entered_ns = now_ns;  // when the driver entered its current state
  std::uint16_t reference = 0;        // the counter a sample in run must follow
  dtg::DtgSample last_good{};
  int polls = 0;
  while (!in.exhausted() && polls < 20000) {
    ++polls;
    const std::uint8_t dt = in.u8();
    now_ns += (dt & 0x80U) != 0 ? (dt & 0x7FU) * 1'000'000ULL : (dt & 0x7FU) * 25'000ULL;
    dev.plan = read_plan(in);
    dev.now_ns = now_ns;
    dev.begin_poll();
    const dtg::DtgState before = drv.state();
    const auto counters_before = counters_of(drv.health());

    const dtg::DtgSample s = drv.poll(now_ns);

    const dtg::DtgState after = drv.state();
    const dtg::DtgHealth& h = drv.health();
    const auto counters_after = counters_of(h);
    check(static_cast<unsigned>(after) <= static_cast<unsigned>(dtg::DtgState::kRun),
          "state in range");
    check(dev.transfers <= 1 && dev.configures <= 1, "at most one transfer per poll");
    if (!config_valid) {
      check(dev.transfers == 0 && dev.configures == 0 && !s.valid && after == dtg::DtgState::kReset,
            "an invalid config never touches the bus");
      continue;
    }
    if (dev.configures == 1) {
      check(before == dtg::DtgState::kReset, "configure() only from reset");
      check(dev.spi.mode == dtg::kSpiMode && dev.spi.bits_per_word == 8 &&
                dev.spi.clock_hz == config.spi_clock_hz,
            "SPI mode 3, 8 bits, the configured clock");
    }
    if (dev.transfers == 1) {
      check_command(dev.tx, before);
    }
    for (std::size_t i = 0; i < counters_after.size(); ++i) {
      check(counters_after[i] >= counters_before[i], "health counters never decrease");
    }
    check(h.consecutive_faults < config.max_consecutive_faults,
          "consecutive faults stay below the limit");
    if (after == dtg::DtgState::kReset && before != dtg::DtgState::kReset) {
      check(h.resets > counters_before[16], "every return to reset is counted");
    }

    // Samples.
    if (s.valid) {
      check_valid_sample(s, dev, drv, before, now_ns);
      if (before == dtg::DtgState::kRun) {
        check(static_cast<std::uint16_t>(s.counter - reference) ==
                  static_cast<std::uint16_t>(s.samples_lost + 1U),
              "the counter follows the reference by samples_lost + 1");
      } else {
        check(s.samples_lost == 0, "no samples lost on the first sample");
      }
      check(h.skipped_samples == counters_before[12] + s.samples_lost,
            "skipped_samples grows by samples_lost");
      last_good = s;
    } else {
      check(is_zero(s), "an invalid sample is all zero");
      check(same(drv.last_good(), last_good), "a rejected frame never changes last_good()");
    }
    if ((before == dtg::DtgState::kRun || s.valid) && dev.transfer_ok &&
        dtg::check_data_frame(dev.rx) == dtg::FrameCheck::kOk) {
      reference = dtg::decode_data_frame(dev.rx).counter;  // the CRC vouches for the counter
    }

    // Progress.
    const std::uint64_t wait = wait_of(before, config);
    if (before == dtg::DtgState::kRun) {
      check(sum(counters_after) > sum(counters_before), "in run every poll changes a counter");
    } else if (after == before) {
      if (wait > 0) {
        check(now_ns < entered_ns + wait, "a waiting state is left at its deadline");
      } else {
        check(before == dtg::DtgState::kReset && h.bus_errors > counters_before[1],
              "a start-up step leaves its state at once (or counts a bus error)");
      }
    }
    if (after != before) {
      entered_ns = now_ns;
    }
  }
  if (std::getenv("GIMBAL_FUZZ_VERBOSE") != nullptr) {  // what an input reached, for a person
    const dtg::DtgHealth& h = drv.health();
    std::fprintf(stderr, "dtg_driver_fuzz: %d polls, state %s, %u good samples, %u resets\n", polls,
                 dtg::to_string(drv.state()), h.good_samples, h.resets);
  }
  return 0;
}
