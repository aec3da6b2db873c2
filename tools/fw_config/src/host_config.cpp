#include "gimbal/fw_config/host_config.hpp"

#include <cmath>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <fstream>
#include <numbers>
#include <optional>
#include <span>

#include "gimbal/config/toml_reader.hpp"
#include "gimbal/config/toml_writer.hpp"
#include "gimbal/estimator/units.hpp"
#include "gimbal/firmware/params/firmware_schema.hpp"
#include "gimbal/firmware/params/param_table.hpp"
#include "gimbal/fw_config/firmware_check.hpp"

namespace gimbal::hostcfg {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

using config::closed;
using config::TomlReader;

void read_realtime(TomlReader& s, platform::linux_os::RealtimeConfig& r) {
  s.integer("priority", r.fifo_priority, 0, 99);
  s.boolean("lock_memory", r.lock_memory);
  std::size_t kib = r.prefault_stack_bytes / 1024;
  s.integer("prefault_stack_kib", kib, 0, 65536);
  r.prefault_stack_bytes = kib * 1024;
  s.integer_list("cpus", r.cpus, 0, 1024, 0, 4095);
}

void read_board(TomlReader& s, BoardConfig& b) {
  s.string("can_interface", b.can_interface);
  s.string("spi_device", b.spi_device);
  s.integer("spi_clock_hz", b.spi_clock_hz, 1'000'000, 8'000'000);
  std::string chip = b.encoder_lines.empty() ? "gpiochip0" : b.encoder_lines.front().chip;
  s.string("encoder_chip", chip);
  std::vector<unsigned> offsets;
  for (const auto& l : b.encoder_lines) {
    offsets.push_back(l.offset);
  }
  s.integer_list("encoder_offsets", offsets, 9, 9, 0, 1023);
  b.encoder_lines.clear();
  for (unsigned o : offsets) {
    b.encoder_lines.push_back({chip, o});
  }
  s.integer("encoder_lines_per_rev", b.encoder_lines_per_rev, 1, 1 << 29);
  s.boolean("encoder_has_index", b.encoder_has_index);
  s.integer_array("encoder_direction", b.encoder_direction, -1, 1);
  s.numbers_in("encoder_offset_deg", b.encoder_offset_rad, kDeg, closed(-360.0, 360.0));
  s.string("pwm_sysfs_root", b.pwm.sysfs_root);
  s.integer("pwm_az_chip", b.pwm.azimuth.chip, 0, 1023);
  s.integer("pwm_az_channel", b.pwm.azimuth.channel, 0, 1023);
  s.integer("pwm_el_chip", b.pwm.elevation.chip, 0, 1023);
  s.integer("pwm_el_channel", b.pwm.elevation.channel, 0, 1023);
  std::uint64_t period = b.pwm.azimuth.period_ns;
  s.integer("pwm_period_ns", period, 1000, 100'000'000);
  b.pwm.azimuth.period_ns = b.pwm.elevation.period_ns = period;
  s.number_in("pwm_az_full_scale_N_m", b.pwm.azimuth.full_scale_N_m, 1.0, closed(1e-3, 1e3));
  s.number_in("pwm_el_full_scale_N_m", b.pwm.elevation.full_scale_N_m, 1.0, closed(1e-3, 1e3));
  s.boolean("pwm_az_inverted", b.pwm.azimuth.inverted);
  s.boolean("pwm_el_inverted", b.pwm.elevation.inverted);
}

}  // namespace

HostConfig default_host_config() {
  HostConfig c;
  c.gimbal = config::default_gimbal_config();
  for (unsigned o = 0; o < 9; ++o) {
    c.board.encoder_lines.push_back({"gpiochip0", o});
  }
  c.board.pwm.azimuth = {.chip = 0,
                         .channel = 0,
                         .period_ns = 50'000,
                         .full_scale_N_m = c.gimbal.controller.tau_max_a_N_m,
                         .inverted = false};
  c.board.pwm.elevation = {.chip = 0,
                           .channel = 1,
                           .period_ns = 50'000,
                           .full_scale_N_m = c.gimbal.controller.tau_max_e_N_m,
                           .inverted = false};
  return c;
}

std::expected<HostConfig, std::string> load_host_config_string(std::string_view toml_text,
                                                               std::string_view source_name) {
  return load_host_config_string(toml_text, source_name, default_host_config());
}

std::expected<HostConfig, std::string> load_host_config_string(std::string_view toml_text,
                                                               std::string_view source_name,
                                                               const HostConfig& base) {
  auto root = config::parse_document(toml_text, source_name);
  if (!root) {
    return std::unexpected(root.error());
  }
  HostConfig c = base;
  TomlReader r(*root);
  config::read_gimbal(r, c.gimbal);
  r.set_check_ranges(true);  // no validator walks [firmware]: its ranges, with the line
  config::visit_firmware(r, c.firmware);
  r.set_check_ranges(false);
  r.section("realtime", [&] { read_realtime(r, c.realtime); });
  r.section("board", [&] { read_board(r, c.board); });
  r.finish();
  if (!r.ok()) {
    return std::unexpected(r.report());
  }
  config::apply_derived(c.gimbal);
  if (auto ok = config::validate_gimbal_config(c.gimbal); !ok) {
    return std::unexpected(ok.error());
  }
  const std::string src(source_name);
  if (auto ok = platform::linux_os::check_realtime_config(c.realtime); !ok) {
    return std::unexpected(fmt::format("{}: realtime: {}", src, ok.error().message));
  }
  if (auto ok = check_firmware(c, src); !ok) {
    return std::unexpected(ok.error());
  }
  return c;
}

std::expected<HostConfig, std::string> load_host_config_file(const std::filesystem::path& path) {
  auto text = config::read_config_text(path);
  if (!text) {
    return std::unexpected(text.error());
  }
  return load_host_config_string(*text, path.string());
}

std::expected<HostConfig, std::string> load_host_config_files(std::span<const std::string> paths) {
  HostConfig c = default_host_config();
  for (const std::string& path : paths) {
    auto text = config::read_config_text(path);
    if (!text) {
      return std::unexpected(text.error());
    }
    auto next = load_host_config_string(*text, path, c);
    if (!next) {
      return std::unexpected(next.error());
    }
    c = std::move(*next);
  }
  return c;
}

void apply_firmware_section(const fw::FirmwareConfig& from, fw::FirmwareConfig& to) {
  // The parameters of [firmware] (firmware_schema.hpp), through the table: no list here. A
  // value out of its range keeps to's: check_firmware() refuses such a config first.
  for (std::uint16_t id = 0; id < fw::params::param_count(); ++id) {
    const auto info = fw::params::describe(from, id);
    if (info && info->name_view().starts_with("firmware.")) {
      (void)fw::params::set(to, id, fw::params::get(from, id).value_or(0.0));
    }
  }
  fw::apply_derived(to);
}

fw::FirmwareConfig firmware_config_for_board(const HostConfig& c) {
  fw::FirmwareConfig f;
  const config::GimbalConfig& sc = c.gimbal;
  f.rates.inner_hz = static_cast<std::uint32_t>(std::llround(sc.inner_rate_hz));
  f.rates.estimator_hz = static_cast<std::uint32_t>(std::llround(sc.estimator_rate_hz));
  f.model = sc.plant;
  f.controller = sc.controller;
  f.estimator = sc.estimator;
  f.fusion.latency_compensation = sc.fusion.latency_compensation;
  f.fusion.history_steps = sc.fusion.history_steps;
  f.dtg.spi_clock_hz = c.board.spi_clock_hz;
  // The highest DTG rate the inner loop reads every sample of (validate() refuses a rate no
  // DTG rate fits), with the widest filter the DTG accepts at it (bandwidth <= ODR / 4,
  // docs/protocols/dtg-spi.md): the driver's default 500 Hz is too wide below 2 kHz.
  if (f.rates.inner_hz > 0 && drivers::dtg::highest_odr_for_inner_period_ns(
                                  est::units::kNsPerS / f.rates.inner_hz, f.dtg.odr)) {
    f.dtg.filter = drivers::dtg::widest_filter_for(f.dtg.odr);
  }
  for (std::size_t i = 0; i < drivers::encoder::kEncoderCount; ++i) {
    drivers::encoder::EncoderConfig& e = f.encoders.encoders[i];
    e.line_a = static_cast<std::uint8_t>(3 * i);
    e.line_b = static_cast<std::uint8_t>(3 * i + 1);
    e.line_index = static_cast<std::uint8_t>(3 * i + 2);
    e.has_index = c.board.encoder_has_index;
    e.lines_per_rev = c.board.encoder_lines_per_rev;
    e.direction = static_cast<std::int8_t>(c.board.encoder_direction[i]);
    e.offset_rad = c.board.encoder_offset_rad[i];
  }
  apply_firmware_section(c.firmware, f);
  return f;
}

std::string host_sections_to_toml(const HostConfig& c) {
  config::TomlWriter w;
  config::visit_firmware(w, c.firmware);
  std::string s = w.text().substr(1);  // without the blank line before [firmware]
  const platform::linux_os::RealtimeConfig& r = c.realtime;
  s += "\n[realtime]\n";
  s += fmt::format("priority = {}\nlock_memory = {}\nprefault_stack_kib = {}\n", r.fifo_priority,
                   r.lock_memory, r.prefault_stack_bytes / 1024);
  s += fmt::format("cpus = [{}]\n", fmt::join(r.cpus, ", "));
  const BoardConfig& b = c.board;
  s += "\n[board]\n";
  s += fmt::format("can_interface = \"{}\"\nspi_device = \"{}\"\nspi_clock_hz = {}\n",
                   b.can_interface, b.spi_device, b.spi_clock_hz);
  std::vector<unsigned> offsets;
  for (const auto& l : b.encoder_lines) {
    offsets.push_back(l.offset);
  }
  s += fmt::format("encoder_chip = \"{}\"\nencoder_offsets = [{}]\n",
                   b.encoder_lines.empty() ? "gpiochip0" : b.encoder_lines.front().chip,
                   fmt::join(offsets, ", "));
  s += fmt::format("encoder_lines_per_rev = {}\nencoder_has_index = {}\n", b.encoder_lines_per_rev,
                   b.encoder_has_index);
  s += fmt::format("encoder_direction = [{}]\n", fmt::join(b.encoder_direction, ", "));
  s += fmt::format("encoder_offset_deg = [{}, {}, {}]\n", b.encoder_offset_rad[0] / kDeg,
                   b.encoder_offset_rad[1] / kDeg, b.encoder_offset_rad[2] / kDeg);
  s += fmt::format("pwm_sysfs_root = \"{}\"\n", b.pwm.sysfs_root);
  s += fmt::format("pwm_az_chip = {}\npwm_az_channel = {}\npwm_el_chip = {}\npwm_el_channel = {}\n",
                   b.pwm.azimuth.chip, b.pwm.azimuth.channel, b.pwm.elevation.chip,
                   b.pwm.elevation.channel);
  s += fmt::format("pwm_period_ns = {}\n", b.pwm.azimuth.period_ns);
  s += fmt::format("pwm_az_full_scale_N_m = {}\npwm_el_full_scale_N_m = {}\n",
                   b.pwm.azimuth.full_scale_N_m, b.pwm.elevation.full_scale_N_m);
  s += fmt::format("pwm_az_inverted = {}\npwm_el_inverted = {}\n", b.pwm.azimuth.inverted,
                   b.pwm.elevation.inverted);
  return s;
}

}  // namespace gimbal::hostcfg
