// libFuzzer target: arbitrary bytes into the DTG frame functions. Properties checked (a
// violation traps, which libFuzzer reports):
// - every 20-byte window checks and decodes without UB;
// - a window that passes check_data_frame() re-encodes to the same bytes, and its increments
//   convert to finite angles that convert back to the same LSB counts;
// - a command frame that decodes re-encodes to the same first six bytes;
// - the saturating conversions take any double (NaN, inf, huge) without UB.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "gimbal/drivers/dtg/dtg_frame.hpp"

namespace dtg = gimbal::drivers::dtg;

namespace {

void require(bool ok) {
  if (!ok) {
    __builtin_trap();
  }
}

void data_window(std::span<const std::uint8_t, dtg::kFrameBytes> in) {
  const dtg::FrameCheck check = dtg::check_data_frame(in);
  const dtg::DataFrame f = dtg::decode_data_frame(in);
  if (check != dtg::FrameCheck::kOk) {
    return;
  }
  std::array<std::uint8_t, dtg::kFrameBytes> again{};
  dtg::encode_data_frame(f, again);
  require(std::memcmp(again.data(), in.data(), dtg::kFrameBytes) == 0);
  const double y = dtg::dtheta_rad(f.dtheta_y_lsb);
  require(std::isfinite(y) && dtg::dtheta_lsb(y) == f.dtheta_y_lsb);
  const double t = dtg::temperature_c(f.temperature_lsb);
  require(dtg::temperature_lsb(t) == f.temperature_lsb);
}

void command_window(std::span<const std::uint8_t, dtg::kFrameBytes> in) {
  const dtg::DecodedCommand d = dtg::decode_command(in);
  if (d.check != dtg::FrameCheck::kOk) {
    return;
  }
  std::array<std::uint8_t, dtg::kFrameBytes> again{};
  dtg::encode_command(d.command, again);
  require(std::memcmp(again.data(), in.data(), dtg::kCommandBytes + 2) == 0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  for (std::size_t at = 0; at + dtg::kFrameBytes <= size; at += dtg::kFrameBytes) {
    const auto window = bytes.subspan(at).first<dtg::kFrameBytes>();
    data_window(window);
    command_window(window);
  }
  for (std::size_t at = 0; at + sizeof(double) <= size; at += sizeof(double)) {
    double x = 0.0;
    std::memcpy(&x, data + at, sizeof(double));
    static_cast<void>(dtg::dtheta_lsb(x));
    static_cast<void>(dtg::temperature_lsb(x));
  }
  if (size >= 4) {
    const auto prev = static_cast<std::uint16_t>((data[0] << 8U) | data[1]);
    const auto next = static_cast<std::uint16_t>((data[2] << 8U) | data[3]);
    require(static_cast<std::uint16_t>(prev + dtg::counter_step(prev, next)) == next);
  }
  return 0;
}
