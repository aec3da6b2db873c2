// The warm start's bias record (firmware/estimation/bias_record.hpp): its layout and what a
// decode refuses.
#include "gimbal/firmware/estimation/bias_record.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

namespace gimbal::fw {
namespace {

est::SavedBias a_record() {
  est::SavedBias s;
  s.bias_rad_s = est::Vec3(1e-5, -4e-4, 6e-4);
  s.sigma_rad_s = est::Vec3(4.8e-5, 3e-5, 3.5e-5);
  s.temperature_c = 31.25;
  s.time_s = 1.8e9 + 0.5;
  return s;
}

TEST(BiasRecord, IsLittleEndianBinary64InTheDocumentedOrderAndRoundTrips) {
  const est::SavedBias s = a_record();
  const auto bytes = encode_bias_record(s);
  // Offset 48: the temperature, little-endian (docs/firmware/store.md, "The bias store").
  std::uint64_t bits = 0;
  for (int i = 7; i >= 0; --i) {
    bits = (bits << 8U) | bytes[48 + static_cast<std::size_t>(i)];
  }
  double t = 0.0;
  std::memcpy(&t, &bits, sizeof t);
  EXPECT_EQ(t, 31.25);
  const auto back = decode_bias_record(bytes);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->bias_rad_s, s.bias_rad_s);
  EXPECT_EQ(back->sigma_rad_s, s.sigma_rad_s);
  EXPECT_EQ(back->temperature_c, s.temperature_c);
  EXPECT_EQ(back->time_s, s.time_s);
}

TEST(BiasRecord, RefusesAnotherLengthAndValuesNoBiasHas) {
  const auto good = encode_bias_record(a_record());
  EXPECT_FALSE(decode_bias_record(std::span<const std::uint8_t>(good).first(63)).has_value());
  std::array<std::uint8_t, 65> longer{};
  std::copy(good.begin(), good.end(), longer.begin());
  EXPECT_FALSE(decode_bias_record(longer).has_value());
  struct Case {
    const char* what;
    void (*edit)(est::SavedBias&);
  };
  const Case cases[] = {
      {"a NaN bias", [](est::SavedBias& s) { s.bias_rad_s.y() = std::nan(""); }},
      {"a bias above 10 deg/s", [](est::SavedBias& s) { s.bias_rad_s.z() = 0.2; }},
      {"a zero sigma", [](est::SavedBias& s) { s.sigma_rad_s.x() = 0.0; }},
      {"a negative sigma", [](est::SavedBias& s) { s.sigma_rad_s.y() = -1e-5; }},
      {"an infinite temperature",
       [](est::SavedBias& s) { s.temperature_c = std::numeric_limits<double>::infinity(); }},
      {"a NaN time", [](est::SavedBias& s) { s.time_s = std::nan(""); }},
  };
  for (const Case& c : cases) {
    est::SavedBias s = a_record();
    c.edit(s);
    EXPECT_FALSE(decode_bias_record(encode_bias_record(s)).has_value()) << c.what;
  }
}

}  // namespace
}  // namespace gimbal::fw
