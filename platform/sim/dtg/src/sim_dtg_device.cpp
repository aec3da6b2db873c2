#include "gimbal/platform/sim/sim_dtg_device.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace gimbal::sim {

namespace dtg = drivers::dtg;

namespace {

// Random stream of the glitch injection (test-only; not part of the scenario's streams).
constexpr std::uint64_t kGlitchStream = 0x01F0;

constexpr std::uint8_t reg(dtg::Reg r) { return static_cast<std::uint8_t>(r); }

std::size_t idx(SimDtgInjection k) { return static_cast<std::size_t>(k); }

/// The driver's checks of a frame in run, as far as the bytes decide them: a frame that passes
/// them carries a new sample (docs/drivers/dtg.md, "Faults and counters").
bool passes_as_new_sample(std::span<const std::uint8_t, dtg::kFrameBytes> f,
                          std::uint16_t previous_counter) {
  if (dtg::check_data_frame(f) != dtg::FrameCheck::kOk) {
    return false;
  }
  const dtg::DataFrame d = dtg::decode_data_frame(f);
  return (d.status & dtg::status::kMarkerMask) == dtg::status::kMarker &&
         (d.status & dtg::status::kDataValid) != 0 &&
         (d.status & dtg::status::kSampleErrors) == 0 && d.counter != previous_counter;
}

}  // namespace

SimDtgDevice::SimDtgDevice(const SimDtgConfig& config)
    : config_(config),
      model_(config.errors, static_cast<double>(dtg::odr_period_ns(config.odr)) * 1e-9,
             config.seed),
      glitch_rng_(config.seed, kGlitchStream),
      period_ns_(dtg::odr_period_ns(config.odr)),
      temperature_override_(config.temperature_c) {
  if (config.errors.quantization_rad_s != 0.0) {
    sim_config_bad_ = true;
    fail(SimDtgErrorKind::kSimConfig,
         "DtgConfig::quantization_rad_s must be 0 (the LSB quantizes)");
  }
}

bool SimDtgDevice::has_error(SimDtgErrorKind kind) const {
  return std::any_of(errors_.begin(), errors_.end(),
                     [kind](const SimDtgError& e) { return e.kind == kind; });
}

void SimDtgDevice::fail(SimDtgErrorKind kind, std::string message) {
  errors_.push_back(SimDtgError{kind, std::move(message)});
}

void SimDtgDevice::inject(SimDtgInjection kind, int frames) { pending_[idx(kind)] += frames; }

int SimDtgDevice::pending_injections() const {
  int n = stuck_ ? 1 : 0;
  for (const int p : pending_) {
    n += p;
  }
  return n;
}

hal::Status SimDtgDevice::DoConfigure(const hal::SpiConfig& config) {
  spi_bad_ = false;
  if (config.mode != dtg::kSpiMode) {
    spi_bad_ = true;
    fail(SimDtgErrorKind::kSpiMode,
         "SPI mode " + std::to_string(config.mode) + ", the DTG needs mode 3 (CPOL=1, CPHA=1)");
  }
  if (config.clock_hz < dtg::kSpiClockMinHz || config.clock_hz > dtg::kSpiClockMaxHz) {
    spi_bad_ = true;
    fail(SimDtgErrorKind::kSpiClock,
         "SPI clock " + std::to_string(config.clock_hz) + " Hz, the DTG needs 1..8 MHz");
  }
  return {};  // the bus accepts any setting; the device is what complains
}

void SimDtgDevice::advance(std::uint64_t dt_ns, const Eigen::Vector3d& w_m_0_m_rad_s) {
  const Eigen::Vector2d w(w_m_0_m_rad_s[1], w_m_0_m_rad_s[2]);
  while (dt_ns > 0) {
    const std::uint64_t step = std::min(dt_ns, period_ns_ - phase_ns_);
    angle_acc_rad_ += w * (static_cast<double>(step) * 1e-9);
    phase_ns_ += step;
    time_ns_ += step;
    dt_ns -= step;
    if (self_test_active_ && time_ns_ >= self_test_end_ns_) {
      self_test_active_ = false;
      self_test_failed_ = fail_self_test_;
    }
    if (phase_ns_ == period_ns_) {
      make_sample();
      phase_ns_ = 0;
      angle_acc_rad_.setZero();
    }
  }
}

void SimDtgDevice::make_sample() {
  const double period_s = static_cast<double>(period_ns_) * 1e-9;
  const Eigen::Vector2d mean_rate = angle_acc_rad_ / period_s;
  // The model is called every period, running or not, so its random streams stay in step
  // with a twin DtgModel built from the same config and seed.
  const gimbal::sim::DtgReading y =
      model_.measure(Eigen::Vector3d(0.0, mean_rate[0], mean_rate[1]));
  last_measured_ = Eigen::Vector2d(y.q_m_rad_s, y.r_m_rad_s);
  if (!running_ || config_mismatch()) {
    sample_valid_ = false;
    return;
  }
  for (int i = 0; i < 2; ++i) {
    double rate = last_measured_[i];
    over_range_[i] = std::abs(rate) > config_.range_rad_s;
    rate = std::clamp(rate, -config_.range_rad_s, config_.range_rad_s);
    const double x = rate * period_s / dtg::kDthetaRadPerLsb + residual_lsb_[i];
    const double n = std::round(x);
    residual_lsb_[i] = x - n;
    dtheta_lsb_[i] = dtg::dtheta_lsb(n * dtg::kDthetaRadPerLsb);
  }
  const int skip = pending_[idx(SimDtgInjection::kDropSample)] > 0 ? 1 : 0;
  pending_[idx(SimDtgInjection::kDropSample)] -= skip;
  stats_.dropped_samples += static_cast<std::uint64_t>(skip);
  counter_ = static_cast<std::uint16_t>(counter_ + 1 + skip);
  sample_valid_ = true;
}

void SimDtgDevice::build_frame(std::span<std::uint8_t, dtg::kFrameBytes> out) {
  dtg::DataFrame f = reply_;
  unsigned s = dtg::status::kMarker;
  const bool valid = sample_valid_ && running_ && !config_mismatch();
  if (valid) {
    s |= dtg::status::kDataValid;
    f.dtheta_y_lsb = dtheta_lsb_[0];
    f.dtheta_z_lsb = dtheta_lsb_[1];
    s |= over_range_[0] ? dtg::status::kOverRangeY : 0U;
    s |= over_range_[1] ? dtg::status::kOverRangeZ : 0U;
  }
  s |= self_test_active_ ? dtg::status::kSelfTestActive : 0U;
  s |= self_test_failed_ ? dtg::status::kSelfTestFail : 0U;
  const double temperature_c = temperature_override_.value_or(model_.temperature_c());
  s |= (temperature_c < -40.0 || temperature_c > 85.0) ? dtg::status::kTemperatureFault : 0U;
  s |= config_mismatch() ? dtg::status::kConfigMismatch : 0U;
  s |= command_error_ ? dtg::status::kCommandError : 0U;
  s |= running_ ? dtg::status::kRunning : 0U;
  f.status = static_cast<std::uint16_t>(s);
  f.counter = counter_;
  f.temperature_lsb = dtg::temperature_lsb(temperature_c);
  dtg::encode_data_frame(f, out);
}

hal::Status SimDtgDevice::DoTransfer(std::span<const std::uint8_t> tx, std::span<std::uint8_t> rx) {
  if (tx.size() != dtg::kFrameBytes) {
    fail(SimDtgErrorKind::kFrameLength,
         "transfer of " + std::to_string(tx.size()) + " bytes, DTG frames are 20");
    std::fill(rx.begin(), rx.end(), std::uint8_t{0xFF});
    return {};
  }
  const std::span<std::uint8_t, dtg::kFrameBytes> out = rx.first<dtg::kFrameBytes>();
  ++stats_.frames;
  // The truth is what a correct driver must reject: an injected frame unless its bytes happen
  // to pass as a new sample (a glitch with a right CRC); in RUN also a genuine frame without a
  // usable new sample (over range, DATA_VALID clear, ...: the device's own verdict).
  // "New" is against the last frame that went out intact (a good CRC), as the driver judges
  // it: a repeat of a frame whose first sending was corrupted delivers that sample for the
  // first time (a long soak's seeds 1080 and 1092 counted such a frame as faulted).
  auto count_frame = [this](bool injected, std::span<const std::uint8_t, dtg::kFrameBytes> f) {
    const bool faulted = (injected || running_) && !passes_as_new_sample(f, last_intact_counter_);
    stats_.faulted_frames += faulted ? 1U : 0U;
    stats_.consecutive_faulted = faulted ? stats_.consecutive_faulted + 1U : 0U;
  };
  if (stuck_) {
    std::copy(last_frame_.begin(), last_frame_.end(), out.begin());
    count_frame(true, last_frame_);
    return {};
  }
  std::array<std::uint8_t, dtg::kFrameBytes> frame{};
  auto take = [this](SimDtgInjection k) {
    if (pending_[idx(k)] > 0) {
      --pending_[idx(k)];
      return true;
    }
    return false;
  };
  bool injected = false;
  if (take(SimDtgInjection::kRepeat)) {
    frame = last_frame_;
    injected = true;
  } else {
    build_frame(frame);
  }
  if (take(SimDtgInjection::kCorruptCrc)) {
    frame[dtg::kFrameBytes - 1] ^= 0x01U;
    injected = true;
  }
  if (take(SimDtgInjection::kGlitch)) {
    for (std::uint8_t& b : frame) {
      b = static_cast<std::uint8_t>(glitch_rng_.next_u64() & 0xFFU);
    }
    injected = true;
  }
  if (take(SimDtgInjection::kAllZero)) {
    frame.fill(0x00);
    injected = true;
  }
  if (take(SimDtgInjection::kAllOne)) {
    frame.fill(0xFF);
    injected = true;
  }
  count_frame(injected, frame);
  std::copy(frame.begin(), frame.end(), out.begin());
  last_frame_ = frame;
  if (dtg::check_data_frame(frame) == dtg::FrameCheck::kOk) {
    last_intact_counter_ = dtg::decode_data_frame(frame).counter;
  }
  execute(tx.first<dtg::kFrameBytes>());
  return {};
}

void SimDtgDevice::reset_registers() {
  odr_reg_ = 1;
  filter_reg_ = 0;
  running_ = false;
  self_test_active_ = false;
  self_test_failed_ = false;
  regs_bad_ = false;
  sample_valid_ = false;
  counter_ = 0;
  residual_lsb_.setZero();
}

void SimDtgDevice::check_run_config() {
  regs_bad_ = false;
  if (odr_reg_ != static_cast<std::uint16_t>(config_.odr)) {
    regs_bad_ = true;
    fail(SimDtgErrorKind::kOdrMismatch, "RUN with ODR code " + std::to_string(odr_reg_) +
                                            ", this simulation samples at code " +
                                            std::to_string(static_cast<unsigned>(config_.odr)));
  }
  const std::uint32_t odr_hz = 500U << odr_reg_;
  if (dtg::filter_bandwidth_hz(static_cast<dtg::Filter>(filter_reg_)) * 4U > odr_hz) {
    regs_bad_ = true;
    fail(SimDtgErrorKind::kFilterTooWide,
         "RUN with filter code " + std::to_string(filter_reg_) + ": bandwidth above ODR / 4");
  }
}

void SimDtgDevice::execute(std::span<const std::uint8_t, dtg::kFrameBytes> tx) {
  const dtg::DecodedCommand d = dtg::decode_command(tx);
  reply_ = dtg::DataFrame{};
  command_error_ = true;
  if (d.check != dtg::FrameCheck::kOk) {
    fail(SimDtgErrorKind::kBadCommand, "command frame rejected (all 0x00, all 0xFF or bad CRC)");
    return;
  }
  const dtg::Command& c = d.command;
  auto reg_value = [this](std::uint8_t r, std::uint16_t& v) {
    switch (r) {
      case reg(dtg::Reg::kWhoAmI):
        v = dtg::kWhoAmIValue;
        return true;
      case reg(dtg::Reg::kOdr):
        v = odr_reg_;
        return true;
      case reg(dtg::Reg::kFilter):
        v = filter_reg_;
        return true;
      case reg(dtg::Reg::kCtrl):
        v = static_cast<std::uint16_t>((running_ ? dtg::kCtrlRun : 0U) |
                                       (self_test_active_ ? dtg::kCtrlSelfTest : 0U));
        return true;
      default:
        return false;
    }
  };
  std::uint16_t value = 0;
  switch (c.cmd) {
    case dtg::Cmd::kNop:
      break;
    case dtg::Cmd::kReadReg:
      if (!reg_value(c.reg, value)) {
        fail(SimDtgErrorKind::kBadRegister, "read of register " + std::to_string(c.reg));
        return;
      }
      break;
    case dtg::Cmd::kReset:
      if (c.value != dtg::kResetKey) {
        fail(SimDtgErrorKind::kBadCommand, "reset without the key 0xA5C3");
        return;
      }
      reset_registers();
      value = dtg::kResetKey;
      break;
    case dtg::Cmd::kWriteReg: {
      const bool standby = !running_ && !self_test_active_;
      bool ok = standby && c.value <= 3U;
      if (c.reg == reg(dtg::Reg::kOdr) && ok) {
        odr_reg_ = c.value;
      } else if (c.reg == reg(dtg::Reg::kFilter) && ok) {
        filter_reg_ = c.value;
      } else if (c.reg == reg(dtg::Reg::kCtrl) && c.value == 0U) {
        running_ = false;
        sample_valid_ = false;
      } else if (c.reg == reg(dtg::Reg::kCtrl) && c.value == dtg::kCtrlSelfTest && standby) {
        self_test_active_ = true;
        self_test_failed_ = false;
        self_test_end_ns_ = time_ns_ + config_.self_test_duration_ns;
      } else if (c.reg == reg(dtg::Reg::kCtrl) && c.value == dtg::kCtrlRun && standby) {
        check_run_config();
        running_ = true;
        sample_valid_ = false;
      } else {
        fail(SimDtgErrorKind::kBadRegister, "write of " + std::to_string(c.value) +
                                                " to register " + std::to_string(c.reg) +
                                                (standby ? "" : " while not in standby"));
        return;
      }
      static_cast<void>(reg_value(c.reg, value));
      break;
    }
    default:
      fail(SimDtgErrorKind::kBadCommand,
           "unknown command byte " + std::to_string(static_cast<unsigned>(c.cmd)));
      return;
  }
  command_error_ = false;
  reply_.reply_cmd = static_cast<std::uint8_t>(c.cmd);
  reply_.reply_reg = c.reg;
  reply_.reply_value = value;
}

}  // namespace gimbal::sim
