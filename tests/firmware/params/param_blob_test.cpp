// The saved parameter set: the changed keys by name, loaded by name (a set from another schema
// loads where its names exist), and every bad blob refused with the key named, never applied.
#include "gimbal/firmware/params/param_blob.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <string>
#include <vector>

#include "param_blob_builder.hpp"

namespace gimbal::fw::params {
namespace {

/// A firmware config that view() gives the table (as the firmware's own).
struct BlobSections {
  FirmwareConfig& view() { return config; }
  FirmwareConfig config;
};

std::uint16_t blob_id(std::string_view name) { return find(name).value(); }

using testing::blob_of;

TEST(ParamBlob, TheChangedKeysRoundTripAndNothingElseIsWritten) {
  BlobSections changed;
  BlobSections defaults;
  ASSERT_TRUE(set(changed.view(), blob_id("controller.wn_elevation_hz"), 42.5));
  ASSERT_TRUE(set(changed.view(), blob_id("estimator.arw_deg_sqrt_h[2]"), 0.0123));
  ASSERT_TRUE(set(changed.view(), blob_id("fusion.history_steps"), 48.0));
  ASSERT_TRUE(set(changed.view(), blob_id("firmware.health.ins_timeout_ms"), 250.0));
  ASSERT_TRUE(set(changed.view(), blob_id("firmware.overrun_policy"), 1.0));
  std::array<std::uint8_t, 512> buf{};
  const auto n = encode_changes(changed.view(), defaults.view(), buf);
  ASSERT_TRUE(n.has_value());
  // Header, then five entries of name + 9 bytes.
  EXPECT_EQ(*n, kBlobHeaderBytes + 5 * 9 + std::string("controller.wn_elevation_hz").size() +
                    std::string("estimator.arw_deg_sqrt_h[2]").size() +
                    std::string("fusion.history_steps").size() +
                    std::string("firmware.health.ins_timeout_ms").size() +
                    std::string("firmware.overrun_policy").size());
  BlobSections loaded;
  const auto applied = apply_blob(std::span(buf).first(*n), loaded.view());
  ASSERT_TRUE(applied.has_value());
  EXPECT_EQ(*applied, 5U);
  EXPECT_EQ(loaded.config.health.ins_timeout_ns, 250'000'000U);
  EXPECT_EQ(loaded.config.overrun_policy, OverrunPolicy::kCatchUp);
  std::array<double, kMaxParams> a{};
  std::array<double, kMaxParams> b{};
  read_all(changed.view(), a);
  read_all(loaded.view(), b);
  EXPECT_EQ(a, b);
}

TEST(ParamBlob, ASetFromAnotherSchemaLoadsByName) {
  // Another writer's order and hash: the names decide.
  auto blob = blob_of({{"fusion.history_steps", 16.0}, {"controller.xi", 0.9}});
  blob[1] = 0xAB;  // another schema's hash
  BlobSections s;
  ASSERT_TRUE(apply_blob(blob, s.view()).has_value());
  EXPECT_EQ(s.config.fusion.history_steps, 16U);
  EXPECT_EQ(s.config.controller.xi, 0.9);
}

TEST(ParamBlob, ARefusedEntryNamesItsKey) {
  struct Case {
    std::vector<std::pair<std::string_view, double>> entries;
    BlobError error;
    const char* key;
  };
  for (const Case& c :
       {Case{{{"controller.xi", 0.9}, {"controller.gone_hz", 1.0}},
             BlobError::kUnknownKey,
             "controller.gone_hz"},
        Case{{{"controller.xi", -1.0}}, BlobError::kBadValue, "controller.xi"},
        Case{{{"fusion.history_steps", 2.5}}, BlobError::kBadValue, "fusion.history_steps"},
        Case{{{"controller.xi", 0.9}, {"controller.xi", 0.8}},
             BlobError::kDuplicate,
             "controller.xi"}}) {
    BlobSections s;
    const auto r = apply_blob(blob_of(c.entries), s.view());
    ASSERT_FALSE(r.has_value()) << c.key;
    EXPECT_EQ(r.error().error, c.error) << c.key;
    EXPECT_EQ(r.error().key_view(), c.key);
  }
}

TEST(ParamBlob, EveryTruncationAndAnExtraByteAreMalformed) {
  const auto blob = blob_of({{"controller.xi", 0.9}, {"estimator.innovation_gate_nis", 20.0}});
  for (std::size_t len = 0; len < blob.size(); ++len) {
    BlobSections s;
    const auto r = apply_blob(std::span(blob).first(len), s.view());
    ASSERT_FALSE(r.has_value()) << len;
    EXPECT_EQ(r.error().error, BlobError::kMalformed) << len;
  }
  auto longer = blob;
  longer.push_back(0);
  BlobSections s;
  EXPECT_EQ(apply_blob(longer, s.view()).error().error, BlobError::kMalformed);
  auto other_format = blob;
  other_format[0] = kBlobFormat + 1;
  EXPECT_EQ(apply_blob(other_format, s.view()).error().error, BlobError::kMalformed);
  auto zero_name = blob;
  zero_name[kBlobHeaderBytes] = 0;
  EXPECT_EQ(apply_blob(zero_name, s.view()).error().error, BlobError::kMalformed);
}

TEST(ParamBlob, ABufferTooSmallIsAnOverflowNamingTheKeyThatDidNotFit) {
  BlobSections changed;
  BlobSections defaults;
  ASSERT_TRUE(set(changed.view(), blob_id("controller.xi"), 0.9));
  std::array<std::uint8_t, kBlobHeaderBytes + 4> small{};
  const auto r = encode_changes(changed.view(), defaults.view(), small);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().error, BlobError::kOverflow);
  EXPECT_EQ(r.error().key_view(), "controller.xi");
}

}  // namespace
}  // namespace gimbal::fw::params
