// gimbal-param's client (tools/gimbal-param/param_client.hpp) against the firmware on the
// simulated board, in lock-step: what the tool does over SocketCAN, without a bus.
#include "param_client.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <string>

#include "../firmware/app/firmware_fixture.hpp"
#include "gimbal/firmware/params/param_table.hpp"
#include "param_file.hpp"
#include "same_values.hpp"

namespace gimbal::tools::param {
namespace {

namespace can = drivers::can;
using fw::Mode;
using fw::testing::FirmwareOnBoard;

/// Requests from the host node; each receive ticks the firmware until a response is there (at
/// most 400 ticks, 0.2 s: the timeout). drop_next loses the next response that comes.
class BoardTransport final : public ParamTransport {
 public:
  explicit BoardTransport(FirmwareOnBoard& f) : f_(f) {}
  std::optional<std::uint8_t> send(const can::ParamReq& r) override {
    can::RawFrame raw = f_.host_tx.encode_next(r);
    if (corrupt_next > 0) {
      --corrupt_next;
      raw.data[0] ^= 0x5AU;  // the CRC: the firmware's receiver refuses the frame
    }
    if (!f_.board->host_can().send(can::to_hal(raw)).has_value()) {
      return std::nullopt;
    }
    return can::e2e_p11_counter(raw.data);
  }
  std::optional<can::ParamRsp> receive() override {
    for (int i = 0; i < 400; ++i) {
      if (next_ < f_.param_responses.size()) {
        const can::ParamRsp r = f_.param_responses[next_++];
        if (drop_next > 0) {
          --drop_next;
          continue;
        }
        return r;
      }
      f_.tick();
    }
    return std::nullopt;
  }
  int drop_next = 0;
  int corrupt_next = 0;

 private:
  FirmwareOnBoard& f_;
  std::size_t next_ = 0;
};

struct ClientOnBoard {
  FirmwareOnBoard f;
  BoardTransport transport{f};
  ParamClient client{transport};
  ClientOnBoard() { EXPECT_TRUE(f.run_until(Mode::kStabilize, 400)); }
};

TEST(ParamClient, DescribesEveryParameterAsTheFirmwareHasIt) {
  ClientOnBoard b;
  const auto info = b.client.info();
  ASSERT_TRUE(info.has_value());
  EXPECT_EQ(info->count, fw::params::param_count());
  EXPECT_EQ(info->schema_hash, fw::params::schema_hash());
  for (std::uint16_t id = 0; id < info->count; ++id) {
    const auto d = b.client.describe(id);
    ASSERT_TRUE(d.has_value()) << id;
    const fw::params::ParamInfo truth = b.f.firmware->params().describe(id).value();
    EXPECT_EQ(d->name, truth.name_view()) << id;
    EXPECT_EQ(d->live, truth.live) << d->name;
    EXPECT_EQ(d->restart, truth.restart) << d->name;
    EXPECT_EQ(d->type, static_cast<std::uint8_t>(truth.type)) << d->name;
    EXPECT_EQ(d->min, static_cast<float>(truth.range.lo)) << d->name;
  }
}

TEST(ParamClient, SetsAppliesAndGetsBackTheExactValue) {
  ClientOnBoard b;
  const auto id = b.client.find("controller.wn_elevation_hz");
  ASSERT_TRUE(id.has_value() && id->has_value());
  ASSERT_TRUE(b.client.set(**id, 57.123456789012345, true).has_value());
  const auto v = b.client.get(**id);
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(std::bit_cast<std::uint64_t>(*v), std::bit_cast<std::uint64_t>(57.123456789012345));
  EXPECT_EQ(b.f.firmware->config().controller.wn_e_hz, 57.123456789012345);
  const auto none = b.client.find("controller.no_such_key");
  ASSERT_TRUE(none.has_value());
  EXPECT_FALSE(none->has_value());
}

TEST(ParamClient, ARefusalComesBackWithTheFirmwaresReason) {
  ClientOnBoard b;
  const auto id = fw::params::find("controller.wn_elevation_hz").value();
  const auto r = b.client.set(id, -1.0, true);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error(), ClientError::kRefused);
  EXPECT_EQ(b.client.status(), static_cast<std::uint32_t>(fw::params::ParamError::kOutOfRange));
  EXPECT_STREQ(status_name(b.client.status()), "out of range");
  const auto mass = fw::params::find("plant.m_m_kg").value();
  ASSERT_FALSE(b.client.set(mass, 12.0, true).has_value());
  EXPECT_STREQ(status_name(b.client.status()), "unsafe mode");
}

TEST(ParamClient, ALostAnswerIsAskedAgain) {
  ClientOnBoard b;
  const auto id = fw::params::find("controller.xi").value();
  b.transport.drop_next = 1;  // the Get's low half
  const std::uint64_t before = b.client.sent();
  const auto v = b.client.get(id);
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(*v, b.f.firmware->config().controller.xi);
  EXPECT_GE(b.client.sent() - before, 2U);
  b.transport.drop_next = 1;  // a SetLow's answer: sent again, and the set completes
  ASSERT_TRUE(b.client.set(id, 0.85, true).has_value());
  EXPECT_EQ(b.f.firmware->config().controller.xi, 0.85);
}

TEST(ParamClient, ItsOwnRefusedFrameIsSentAgainAndAnothersRefusalPassedOver) {
  ClientOnBoard b;
  const auto id = fw::params::find("controller.xi").value();
  b.transport.corrupt_next = 1;
  std::uint64_t before = b.client.sent();
  ASSERT_TRUE(b.client.get(id).has_value());
  EXPECT_EQ(b.client.sent() - before, 2U);  // refused (its counter echoed), then answered
  EXPECT_EQ(b.f.firmware->param_link().counters().refused_frames, 1U);
  // Another sender's bad frame, refused and answered Refused with its counter, just before
  // ours: passed over, our request is not sent twice.
  b.f.run_ticks(fw::ParamLink::kRefusedAnswerTicks);
  can::RawFrame other = b.f.host_tx.encode_next(can::param_request(can::ParamOp::kInfo));
  other.data[0] ^= 0x5AU;
  ASSERT_TRUE(b.f.board->host_can().send(can::to_hal(other)).has_value());
  before = b.client.sent();
  ASSERT_TRUE(b.client.info().has_value());
  EXPECT_EQ(b.client.sent() - before, 1U);
  EXPECT_EQ(b.f.firmware->param_link().counters().refused_frames, 2U);
}

TEST(ParamClient, ADumpLoadsBackAndALoadIsAppliedTogether) {
  ClientOnBoard b;
  std::vector<ParamValue> values;
  const auto info = b.client.info().value();
  for (std::uint16_t id = 0; id < info.count; ++id) {
    const auto d = b.client.describe(id).value();
    values.push_back({d.name, d.type, b.client.get(id).value()});
  }
  const std::string text = dump_params(info.schema_hash, values);
  auto parsed = parse_params(text, "dump.toml");
  ASSERT_TRUE(parsed.has_value()) << parsed.error();
  EXPECT_TRUE(parsed->has_schema);
  EXPECT_EQ(parsed->schema_hash, info.schema_hash);
  test::expect_same_values(parsed->values, values);
  // The whole dump loaded back in STABILIZE: every value is the one it has, no change, so the
  // keys that are not live are accepted too.
  for (const ParamValue& v : parsed->values) {
    const auto id = fw::params::find(v.name).value();
    EXPECT_TRUE(b.client.set(id, v.value, false).has_value()) << v.name;
  }
  ASSERT_TRUE(b.client.commit().has_value());
  EXPECT_EQ(b.f.firmware->params().counters().refused_unsafe_mode, 0U);
  // A load of two live keys: staged, then one commit.
  auto edited = parse_params(
      "[params]\n\"controller.wn_elevation_hz\" = 52.5\n\"controller.xi\" = 0.75\n", "x.toml");
  ASSERT_TRUE(edited.has_value());
  for (const ParamValue& v : edited->values) {
    const auto id = b.client.find(v.name).value().value();
    ASSERT_TRUE(b.client.set(id, v.value, false).has_value());
  }
  EXPECT_EQ(b.f.firmware->config().controller.xi, 0.8);  // staged only
  ASSERT_TRUE(b.client.commit().has_value());
  EXPECT_EQ(b.f.firmware->config().controller.wn_e_hz, 52.5);
  EXPECT_EQ(b.f.firmware->config().controller.xi, 0.75);
}

}  // namespace
}  // namespace gimbal::tools::param
