#include "gimbal/drivers/dtg/dtg_driver.hpp"

#include <cmath>

namespace gimbal::drivers::dtg {

namespace {

constexpr std::uint8_t reg(Reg r) { return static_cast<std::uint8_t>(r); }

bool is_init_state(DtgState s) { return s != DtgState::kRun; }

}  // namespace

const char* to_string(DtgState s) {
  switch (s) {
    case DtgState::kReset:
      return "reset";
    case DtgState::kResetWait:
      return "reset-wait";
    case DtgState::kReadId:
      return "read-id";
    case DtgState::kWriteOdr:
      return "write-odr";
    case DtgState::kWriteFilter:
      return "write-filter";
    case DtgState::kVerifyOdr:
      return "verify-odr";
    case DtgState::kVerifyFilter:
      return "verify-filter";
    case DtgState::kStartSelfTest:
      return "start-self-test";
    case DtgState::kSelfTest:
      return "self-test";
    case DtgState::kStartRun:
      return "start-run";
    case DtgState::kStart:
      return "start";
    case DtgState::kRun:
      return "run";
  }
  return "unknown";
}

DtgDriver::DtgDriver(hal::SpiDevice& spi, const DtgDriverConfig& config)
    : spi_(spi), config_(config), config_ok_(valid_config(config)) {}

bool DtgDriver::valid_config(const DtgDriverConfig& c) {
  if (c.spi_clock_hz < kSpiClockMinHz || c.spi_clock_hz > kSpiClockMaxHz) {
    return false;
  }
  if (static_cast<unsigned>(c.odr) > 3U || static_cast<unsigned>(c.filter) > 3U) {
    return false;
  }
  for (double m : c.correction) {
    if (!std::isfinite(m)) {
      return false;
    }
  }
  return c.max_consecutive_faults >= 1U;
}

Command DtgDriver::command_for(DtgState s) const {
  switch (s) {
    case DtgState::kReset:
      return {Cmd::kReset, 0, kResetKey};
    case DtgState::kReadId:
      return {Cmd::kReadReg, reg(Reg::kWhoAmI), 0};
    case DtgState::kWriteOdr:
      return {Cmd::kWriteReg, reg(Reg::kOdr), static_cast<std::uint16_t>(config_.odr)};
    case DtgState::kWriteFilter:
      return {Cmd::kWriteReg, reg(Reg::kFilter), static_cast<std::uint16_t>(config_.filter)};
    case DtgState::kVerifyOdr:
      return {Cmd::kReadReg, reg(Reg::kOdr), 0};
    case DtgState::kVerifyFilter:
      return {Cmd::kReadReg, reg(Reg::kFilter), 0};
    case DtgState::kStartSelfTest:
      return {Cmd::kWriteReg, reg(Reg::kCtrl), kCtrlSelfTest};
    case DtgState::kStartRun:
      return {Cmd::kWriteReg, reg(Reg::kCtrl), kCtrlRun};
    case DtgState::kResetWait:
    case DtgState::kSelfTest:
    case DtgState::kStart:
    case DtgState::kRun:
      return {Cmd::kNop, 0, 0};
  }
  return {Cmd::kNop, 0, 0};
}

DtgDriver::Reply DtgDriver::reply_for(const Command& c) const {
  Reply r{true, c.cmd, c.reg, false, 0};
  switch (c.cmd) {
    case Cmd::kReset:
      r.check = false;
      break;  // the device was resetting: no defined reply
    case Cmd::kNop:
      r.check_value = true;
      break;
    case Cmd::kWriteReg:
      r.check_value = true;
      r.value = c.value;
      break;
    case Cmd::kReadReg:
      r.check_value = true;
      if (c.reg == reg(Reg::kWhoAmI)) {
        r.value = kWhoAmIValue;
      } else if (c.reg == reg(Reg::kOdr)) {
        r.value = static_cast<std::uint16_t>(config_.odr);
      } else if (c.reg == reg(Reg::kFilter)) {
        r.value = static_cast<std::uint16_t>(config_.filter);
      } else {
        r.check_value = false;
      }
      break;
  }
  return r;
}

bool DtgDriver::reply_matches(const DataFrame& f) const {
  if ((f.status & status::kCommandError) != 0U) {
    return false;
  }
  if (!expected_.check) {
    return true;
  }
  return f.reply_cmd == static_cast<std::uint8_t>(expected_.cmd) && f.reply_reg == expected_.reg &&
         (!expected_.check_value || f.reply_value == expected_.value);
}

bool DtgDriver::count_frame_fault(FrameCheck check) {
  switch (check) {
    case FrameCheck::kOk:
      return false;
    case FrameCheck::kAllZero:
      ++health_.all_zero_frames;
      break;
    case FrameCheck::kAllOne:
      ++health_.all_one_frames;
      break;
    case FrameCheck::kBadCrc:
      ++health_.crc_errors;
      break;
    case FrameCheck::kBadMarker:
      ++health_.marker_errors;
      break;
  }
  return true;
}

bool DtgDriver::count_sample_fault(const DataFrame& f) {
  const std::uint16_t s = f.status;
  if ((s & (status::kOverRangeY | status::kOverRangeZ)) != 0U) {
    ++health_.over_range;
  }
  if ((s & status::kTemperatureFault) != 0U) {
    ++health_.temperature_faults;
  }
  if ((s & status::kSelfTestFail) != 0U) {
    ++health_.self_test_failures;
  }
  if ((s & status::kConfigMismatch) != 0U) {
    ++health_.config_mismatches;
  }
  if ((s & status::kSampleErrors) != 0U) {
    return true;
  }
  if ((s & status::kDataValid) == 0U) {
    ++health_.not_ready;
    return true;
  }
  return false;
}

DtgSample DtgDriver::make_sample(const DataFrame& f, std::uint64_t now_ns) const {
  const double raw_y = dtheta_rad(f.dtheta_y_lsb);
  const double raw_z = dtheta_rad(f.dtheta_z_lsb);
  const auto& m = config_.correction;
  const double period_s = static_cast<double>(odr_period_ns(config_.odr)) * 1e-9;
  DtgSample out;
  out.time_ns = now_ns;
  out.counter = f.counter;
  out.dtheta_y_rad = m[0] * raw_y + m[1] * raw_z;
  out.dtheta_z_rad = m[2] * raw_y + m[3] * raw_z;
  out.rate_y_rad_s = out.dtheta_y_rad / period_s;
  out.rate_z_rad_s = out.dtheta_z_rad / period_s;
  out.temperature_c = temperature_c(f.temperature_lsb);
  out.valid = true;
  return out;
}

void DtgDriver::go_reset() {
  state_ = DtgState::kReset;
  health_.consecutive_faults = 0;
  expected_ = Reply{};
}

void DtgDriver::init_fault(bool is_timeout) {
  ++(is_timeout ? health_.timeouts : health_.init_failures);
  ++health_.resets;
  go_reset();
}

void DtgDriver::run_fault() {
  if (++health_.consecutive_faults >= config_.max_consecutive_faults) {
    ++health_.resets;
    go_reset();
  }
}

DtgSample DtgDriver::poll(std::uint64_t now_ns) {
  if (!config_ok_) {
    return {};
  }
  if (state_ == DtgState::kResetWait) {
    if (now_ns < deadline_ns_) {
      return {};
    }
    state_ = DtgState::kReadId;
  }
  if (state_ == DtgState::kReset) {
    const hal::SpiConfig spi_config{kSpiMode, config_.spi_clock_hz, 8};
    if (!spi_.configure(spi_config)) {
      ++health_.bus_errors;
      return {};
    }
  }

  const Command command = command_for(state_);
  std::array<std::uint8_t, kFrameBytes> tx{};
  std::array<std::uint8_t, kFrameBytes> rx{};
  encode_command(command, tx);
  const hal::Status status = spi_.transfer(tx, rx);

  if (state_ == DtgState::kReset) {
    if (!status) {
      ++health_.bus_errors;
      return {};
    }
    state_ = DtgState::kResetWait;
    deadline_ns_ = now_ns + config_.reset_delay_ns;
    expected_ = Reply{};
    return {};
  }

  bool frame_ok = false;
  if (!status) {
    ++health_.bus_errors;
  } else {
    frame_ok = !count_frame_fault(check_data_frame(rx));
  }
  const DataFrame frame = decode_data_frame(rx);
  const DtgSample out = step(now_ns, frame, frame_ok);
  if (state_ != DtgState::kReset) {
    expected_ = reply_for(command);
  }
  return out;
}

DtgSample DtgDriver::step(std::uint64_t now_ns, const DataFrame& f, bool frame_ok) {
  if (!frame_ok) {
    if (is_init_state(state_)) {
      init_fault(false);
    } else {
      run_fault();
    }
    return {};
  }
  const bool reply_ok = reply_matches(f);
  if (state_ == DtgState::kRun) {
    if (!reply_ok) {
      ++health_.command_errors;  // our NOP was garbled on MOSI: the sample is still good
    }
    if (count_sample_fault(f)) {
      last_counter_ = f.counter;  // the CRC vouches for the counter
      run_fault();
      return {};
    }
    const std::uint16_t advance = counter_step(last_counter_, f.counter);
    if (advance == 0U) {
      ++health_.repeated_samples;
      run_fault();
      return {};
    }
    last_counter_ = f.counter;
    DtgSample out = make_sample(f, now_ns);
    out.samples_lost = static_cast<std::uint16_t>(advance - 1U);
    health_.skipped_samples += out.samples_lost;
    ++health_.good_samples;
    health_.consecutive_faults = 0;
    last_good_ = out;
    return out;
  }

  // Start-up: any fault restarts from reset.
  if (!reply_ok) {
    ++health_.command_errors;
    init_fault(false);
    return {};
  }
  if ((f.status & status::kConfigMismatch) != 0U) {
    ++health_.config_mismatches;
    init_fault(false);
    return {};
  }
  switch (state_) {
    case DtgState::kReadId:
      state_ = DtgState::kWriteOdr;
      break;
    case DtgState::kWriteOdr:
      state_ = DtgState::kWriteFilter;
      break;
    case DtgState::kWriteFilter:
      state_ = DtgState::kVerifyOdr;
      break;
    case DtgState::kVerifyOdr:
      state_ = DtgState::kVerifyFilter;
      break;
    case DtgState::kVerifyFilter:
      state_ = DtgState::kStartSelfTest;
      break;
    case DtgState::kStartSelfTest:
      state_ = DtgState::kSelfTest;
      deadline_ns_ = now_ns + config_.self_test_timeout_ns;
      break;
    case DtgState::kSelfTest:
      if ((f.status & status::kSelfTestActive) != 0U) {
        if (now_ns >= deadline_ns_) {
          init_fault(true);
        }
      } else if ((f.status & status::kSelfTestFail) != 0U) {
        ++health_.self_test_failures;
        init_fault(false);
      } else {
        state_ = DtgState::kStartRun;
      }
      break;
    case DtgState::kStartRun:
      state_ = DtgState::kStart;
      deadline_ns_ = now_ns + config_.start_timeout_ns;
      break;
    case DtgState::kStart: {
      if ((f.status & status::kDataValid) != 0U && (f.status & status::kSampleErrors) == 0U) {
        state_ = DtgState::kRun;
        last_counter_ = f.counter;
        health_.consecutive_faults = 0;
        ++health_.good_samples;
        last_good_ = make_sample(f, now_ns);
        return last_good_;
      }
      if ((f.status & status::kSampleErrors) != 0U) {
        static_cast<void>(count_sample_fault(f));  // counts the kinds; the frame is rejected
        init_fault(false);
      } else if (now_ns >= deadline_ns_) {
        init_fault(true);
      }
      break;
    }
    case DtgState::kReset:
    case DtgState::kResetWait:
    case DtgState::kRun:
      break;
  }
  return {};
}

}  // namespace gimbal::drivers::dtg
