// What the replay tests share: the committed captures loaded, the default firmware config, and
// frames rewritten or made with a valid E2E counter and CRC (hostile but well-formed input).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>

#include "gimbal/capture/writer.hpp"
#include "gimbal/drivers/can/codec.hpp"
#include "gimbal/drivers/can/crc8.hpp"
#include "gimbal/fw_config/host_config.hpp"
#include "gimbal/replay/capture_input.hpp"

namespace gimbal::replay::test {

inline const std::string kData = GIMBAL_TEST_DATA;

inline LoadedCapture load_file(const std::string& name) {
  auto c = load_capture_file(kData + "/" + name);  // with its metadata sidecar
  EXPECT_TRUE(c) << c.error();
  find_clock_offset(*c);
  return std::move(*c);
}

inline LoadedCapture load_text(const std::string& text) {
  std::istringstream in(text);
  LoadedCapture c = load_capture(in);
  find_clock_offset(c);
  return c;
}

inline fw::FirmwareConfig default_firmware_config() {
  fw::FirmwareConfig fc = hostcfg::firmware_config_for_board(hostcfg::default_host_config());
  fw::apply_derived(fc);
  return fc;
}

/// The frames as capture lines again (through the reader on load_text: its time checks apply).
inline std::string capture_text(const LoadedCapture& c) {
  std::ostringstream out;
  capture::CaptureWriter w(out, "can0");
  for (const LoadedCapture::Frame& f : c.frames) {
    hal::CanFrame h;
    h.id = f.id;
    h.dlc = f.dlc;
    std::copy_n(f.data.begin(), 8, h.data.begin());
    h.rx_time_ns = f.time_us * 1000U;
    EXPECT_TRUE(w.write(h));
  }
  return out.str();
}

/// Decodes a frame of message Msg (false if it is not one, or fails its CRC).
template <class Msg>
bool decode(const LoadedCapture::Frame& f, Msg& m) {
  drivers::can::Payload p{};
  std::copy_n(f.data.begin(), p.size(), p.begin());
  return f.id == Msg::kId && drivers::can::check_e2e_crc(Msg::kId, p) &&
         drivers::can::unpack(p, m) == drivers::can::DecodeStatus::kOk;
}

/// Re-encodes `f` with `m`, keeping its E2E counter (a new, valid CRC).
template <class Msg>
void encode_into(LoadedCapture::Frame& f, const Msg& m) {
  drivers::can::Payload p{};
  std::copy_n(f.data.begin(), p.size(), p.begin());
  const drivers::can::RawFrame r = drivers::can::encode(m, drivers::can::e2e_p11_counter(p));
  std::copy_n(r.data.begin(), 8, f.data.begin());
  f.dlc = r.dlc;
}

}  // namespace gimbal::replay::test
