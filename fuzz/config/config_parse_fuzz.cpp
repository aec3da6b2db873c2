// libFuzzer target: arbitrary bytes as a TOML config document. The loader must refuse bad
// input with a message (never crash, hang, or accept a config that fails validation), and a
// config it accepts must survive to_toml -> load unchanged.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "gimbal/scenario/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto loaded = gimbal::sim::load_config_string(text, "<fuzz>");
  if (!loaded) {
    if (loaded.error().empty()) {
      std::abort();  // a refusal must say why
    }
    return 0;
  }
  if (!gimbal::sim::validate_config(*loaded)) {
    std::abort();  // the loader accepted what the validator refuses
  }
  const auto again = gimbal::sim::load_config_string(gimbal::sim::to_toml(*loaded), "<round trip>");
  if (!again || gimbal::sim::to_toml(*again) != gimbal::sim::to_toml(*loaded)) {
    std::abort();
  }
  return 0;
}
