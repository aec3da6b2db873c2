// The bias store's record (firmware/estimation/bias_record.hpp): its layout, the migration of a
// version-1 record, and what a decode refuses.
#include "gimbal/firmware/estimation/bias_record.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

namespace gimbal::fw {
namespace {

BiasRecord a_record() {
  BiasRecord r;
  r.saved.bias_rad_s = est::Vec3(1e-5, -4e-4, 6e-4);
  r.saved.sigma_rad_s = est::Vec3(4.8e-5, 3e-5, 3.5e-5);
  r.saved.temperature_c = 31.25;
  r.saved.time_s = 1.8e9 + 0.5;
  r.bins[30] = {.count = 12, .bias_y_rad_s = 5e-4, .bias_z_rad_s = -2e-4};
  r.bins[63] = {.count = TemperatureModel::kMaxBinCount, .bias_y_rad_s = 1e-4, .bias_z_rad_s = 0.0};
  return r;
}

double f64_at(const std::array<std::uint8_t, kBiasRecordBytes>& bytes, std::size_t at) {
  std::uint64_t bits = 0;
  for (std::size_t i = 8; i-- > 0;) {
    bits = (bits << 8U) | bytes[at + i];
  }
  double v = 0.0;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

TEST(BiasRecord, IsLittleEndianInTheDocumentedOrderAndRoundTrips) {
  const BiasRecord r = a_record();
  const auto bytes = encode_bias_record(r);
  EXPECT_EQ(bytes.size(), 1344U);
  EXPECT_EQ(f64_at(bytes, 48), 31.25);  // the temperature (docs/firmware/store.md)
  const std::size_t bin30 = kBiasRecordV1Bytes + 30 * kTemperatureBinBytes;
  EXPECT_EQ(bytes[bin30], 12U);
  EXPECT_EQ(f64_at(bytes, bin30 + 4), 5e-4);
  const auto back = decode_bias_record(kBiasRecordVersion, bytes);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->saved.bias_rad_s, r.saved.bias_rad_s);
  EXPECT_EQ(back->saved.sigma_rad_s, r.saved.sigma_rad_s);
  EXPECT_EQ(back->saved.temperature_c, r.saved.temperature_c);
  EXPECT_EQ(back->saved.time_s, r.saved.time_s);
  EXPECT_EQ(back->bins, r.bins);
}

TEST(BiasRecord, AVersionOneRecordMigratesWithEmptyBins) {
  const auto bytes = encode_bias_record(a_record());
  const auto back =
      decode_bias_record(kBiasRecordV1, std::span<const std::uint8_t>(bytes).first(64));
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->saved.bias_rad_s, a_record().saved.bias_rad_s);
  EXPECT_EQ(back->bins, TemperatureModel::Bins{});
}

TEST(BiasRecord, RefusesAnotherVersionOrLengthAndValuesNoBiasHas) {
  const auto good = encode_bias_record(a_record());
  EXPECT_FALSE(decode_bias_record(3, good).has_value());
  EXPECT_FALSE(decode_bias_record(kBiasRecordV1, good).has_value());  // v1 is 64 bytes
  EXPECT_FALSE(
      decode_bias_record(kBiasRecordVersion, std::span<const std::uint8_t>(good).first(1343)));
  struct Case {
    const char* what;
    void (*edit)(BiasRecord&);
  };
  const Case cases[] = {
      {"a NaN bias", [](BiasRecord& r) { r.saved.bias_rad_s.y() = std::nan(""); }},
      {"a bias above 10 deg/s", [](BiasRecord& r) { r.saved.bias_rad_s.z() = 0.2; }},
      {"a zero sigma", [](BiasRecord& r) { r.saved.sigma_rad_s.x() = 0.0; }},
      {"a negative sigma", [](BiasRecord& r) { r.saved.sigma_rad_s.y() = -1e-5; }},
      {"an infinite temperature",
       [](BiasRecord& r) { r.saved.temperature_c = std::numeric_limits<double>::infinity(); }},
      {"a NaN time", [](BiasRecord& r) { r.saved.time_s = std::nan(""); }},
      {"a bin count above the cap",
       [](BiasRecord& r) { r.bins[5].count = TemperatureModel::kMaxBinCount + 1; }},
      {"a NaN bin", [](BiasRecord& r) { r.bins[7].bias_z_rad_s = std::nan(""); }},
      {"a bin beyond 10 deg/s", [](BiasRecord& r) { r.bins[8].bias_y_rad_s = -0.2; }},
  };
  for (const Case& c : cases) {
    BiasRecord r = a_record();
    c.edit(r);
    EXPECT_FALSE(decode_bias_record(kBiasRecordVersion, encode_bias_record(r)).has_value())
        << c.what;
  }
}

}  // namespace
}  // namespace gimbal::fw
