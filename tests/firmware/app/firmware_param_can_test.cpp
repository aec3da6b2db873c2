// The parameter service over CAN (GMB_ParamReq -> GMB_ParamRsp, docs/firmware/parameters.md,
// "On CAN"), through the whole firmware on the simulated board: every operation answered, the
// set applied at the next inner tick, every refusal answered with its reason and counted, and
// a flood or a bad CRC never acted on (their timing: bench_firmware and gimbal-fw-sim).
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "firmware_fixture.hpp"
#include "gimbal/firmware/params/param_table.hpp"
#include "gimbal/platform/sim/flash_slots.hpp"

namespace gimbal::fw {
namespace {

namespace can = drivers::can;
using can::ParamOp;
using params::ParamError;
using testing::FirmwareOnBoard;

constexpr std::uint64_t kCanTicksPerS = 2000;

std::uint16_t param_id(std::string_view name) { return params::find(name).value(); }

/// Sends the requests, one tick after each, and returns the responses that came back.
std::vector<can::ParamRsp> ask(FirmwareOnBoard& f, std::initializer_list<can::ParamReq> reqs) {
  f.param_responses.clear();
  for (const can::ParamReq& r : reqs) {
    f.send_from_host(r);
    f.tick();
  }
  f.tick();
  return f.param_responses;
}

/// A request the health task answers (Save): ticks until its response, at most 0.5 s.
can::ParamRsp ask_and_wait(FirmwareOnBoard& f, const can::ParamReq& r) {
  f.param_responses.clear();
  f.send_from_host(r);
  for (std::uint64_t i = 0; i < kCanTicksPerS / 2 && f.param_responses.empty(); ++i) {
    f.tick();
  }
  EXPECT_EQ(f.param_responses.size(), 1U);
  return f.param_responses.empty() ? can::ParamRsp{} : f.param_responses.front();
}

can::ParamRsp ask_one(FirmwareOnBoard& f, const can::ParamReq& r) {
  const auto got = ask(f, {r});
  EXPECT_EQ(got.size(), 1U);
  return got.empty() ? can::ParamRsp{} : got.front();
}

/// A set's two frames; the SetHigh's response.
can::ParamRsp set_over_can(FirmwareOnBoard& f, std::uint16_t id, double value, bool commit) {
  const auto reqs = can::param_set_requests(id, value, commit);
  const auto got = ask(f, {reqs[0], reqs[1]});
  EXPECT_EQ(got.size(), 2U);
  return got.empty() ? can::ParamRsp{} : got.back();
}

TEST(FirmwareParamCan, InfoGivesTheCountAndTheSchemaHash) {
  FirmwareOnBoard f;
  ASSERT_TRUE(f.run_until(Mode::kStabilize, 400));
  const can::ParamRsp r = ask_one(f, can::param_request(ParamOp::kInfo));
  EXPECT_EQ(r.op, static_cast<std::uint32_t>(ParamOp::kInfo));
  EXPECT_EQ(r.status, 0U);
  EXPECT_EQ(r.id, params::param_count());
  EXPECT_EQ(r.word, params::schema_hash());
}

TEST(FirmwareParamCan, DescribeSpellsTheNameAndGivesTypeLiveRangeAndDefault) {
  FirmwareOnBoard f;
  ASSERT_TRUE(f.run_until(Mode::kStabilize, 400));
  const std::uint16_t id = param_id("controller.wn_elevation_hz");
  std::string name;
  for (std::uint32_t part = 0; part <= 11; ++part) {
    const can::ParamRsp r = ask_one(f, can::param_request(ParamOp::kDescribe, id, part));
    ASSERT_EQ(r.status, 0U);
    EXPECT_EQ(r.arg, part);
    for (int k = 0; k < 4; ++k) {
      const char c = static_cast<char>((r.word >> (8 * k)) & 0xFFU);
      if (c != '\0') {
        name.push_back(c);
      }
    }
  }
  EXPECT_EQ(name, "controller.wn_elevation_hz");
  const params::ParamInfo info = f.firmware->params().describe(id).value();
  const can::ParamRsp meta = ask_one(f, can::param_request(ParamOp::kDescribe, id, 12));
  EXPECT_EQ(meta.word & 0xFFU, static_cast<std::uint32_t>(info.type));
  EXPECT_EQ((meta.word >> 8) & 1U, 1U);  // live
  const can::ParamRsp lo = ask_one(f, can::param_request(ParamOp::kDescribe, id, 13));
  const can::ParamRsp hi = ask_one(f, can::param_request(ParamOp::kDescribe, id, 14));
  const can::ParamRsp def = ask_one(f, can::param_request(ParamOp::kDescribe, id, 15));
  EXPECT_EQ(can::param_float(lo.word), static_cast<float>(info.range.lo));
  EXPECT_EQ(can::param_float(hi.word), static_cast<float>(info.range.hi));
  EXPECT_EQ(can::param_float(def.word),
            static_cast<float>(f.firmware->params().default_value(id).value()));
  // A mass is not live.
  const can::ParamRsp mass =
      ask_one(f, can::param_request(ParamOp::kDescribe, param_id("plant.m_m_kg"), 12));
  EXPECT_EQ((mass.word >> 8) & 1U, 0U);
}

TEST(FirmwareParamCan, GetGivesTheExactDoubleInTwoHalves) {
  FirmwareOnBoard f;
  ASSERT_TRUE(f.run_until(Mode::kStabilize, 400));
  const std::uint16_t id = param_id("estimator.arw_deg_sqrt_h[1]");
  const auto got = ask(f, {can::param_request(ParamOp::kGet, id)});
  ASSERT_EQ(got.size(), 2U);
  EXPECT_EQ(got[0].arg, 0U);
  EXPECT_EQ(got[1].arg, 1U);
  EXPECT_EQ(got[0].id, id);
  const double want = f.firmware->params().get(id).value();
  EXPECT_EQ(std::bit_cast<std::uint64_t>(can::param_value(got[0].word, got[1].word)),
            std::bit_cast<std::uint64_t>(want));
}

TEST(FirmwareParamCan, ALiveSetIsAppliedAtTheNextTickAndReadBack) {
  FirmwareOnBoard f;
  ASSERT_TRUE(f.run_until(Mode::kStabilize, 400));
  f.run_ticks(kCanTicksPerS);
  const std::uint16_t id = param_id("controller.wn_elevation_hz");
  const can::ParamRsp r = set_over_can(f, id, 57.25, true);
  EXPECT_EQ(r.op, static_cast<std::uint32_t>(ParamOp::kSetHigh));
  EXPECT_EQ(r.status, 0U);
  EXPECT_EQ(f.firmware->config().controller.wn_e_hz, 57.25);
  const auto got = ask(f, {can::param_request(ParamOp::kGet, id)});
  ASSERT_EQ(got.size(), 2U);
  EXPECT_EQ(can::param_value(got[0].word, got[1].word), 57.25);
  f.run_ticks(2 * kCanTicksPerS);
  EXPECT_EQ(f.firmware->mode(), Mode::kStabilize);
}

TEST(FirmwareParamCan, AGroupWaitsForItsCommitAndIsAppliedTogether) {
  FirmwareOnBoard f;
  ASSERT_TRUE(f.run_until(Mode::kStabilize, 400));
  const double xi_before = f.firmware->config().controller.xi;
  EXPECT_EQ(set_over_can(f, param_id("controller.wn_elevation_hz"), 55.0, false).status, 0U);
  EXPECT_EQ(set_over_can(f, param_id("controller.xi"), 0.9, false).status, 0U);
  f.run_ticks(10);
  EXPECT_EQ(f.firmware->config().controller.wn_e_hz, 0.0);  // staged, not applied
  EXPECT_EQ(f.firmware->config().controller.xi, xi_before);
  const can::ParamRsp c = ask_one(f, can::param_request(ParamOp::kCommit));
  EXPECT_EQ(c.status, 0U);
  EXPECT_EQ(f.firmware->config().controller.wn_e_hz, 55.0);
  EXPECT_EQ(f.firmware->config().controller.xi, 0.9);
  EXPECT_EQ(f.firmware->params().counters().applied, 1U);
}

TEST(FirmwareParamCan, EachRefusalIsAnsweredWithItsReasonAndCounted) {
  FirmwareOnBoard f;
  ASSERT_TRUE(f.run_until(Mode::kStabilize, 400));
  const auto status = [](ParamError e) { return static_cast<std::uint32_t>(e); };
  EXPECT_EQ(ask_one(f, can::param_request(ParamOp::kGet, 250)).status,
            status(ParamError::kUnknownId));
  EXPECT_EQ(set_over_can(f, param_id("controller.wn_elevation_hz"), -5.0, true).status,
            status(ParamError::kOutOfRange));
  EXPECT_EQ(set_over_can(f, param_id("controller.wn_elevation_hz"), std::nan(""), true).status,
            status(ParamError::kOutOfRange));
  EXPECT_EQ(set_over_can(f, param_id("plant.m_m_kg"), 15.0, true).status,
            status(ParamError::kUnsafeMode));

  // A SetHigh without its SetLow.
  const auto reqs = can::param_set_requests(param_id("controller.xi"), 0.9, true);
  EXPECT_EQ(ask_one(f, reqs[1]).status, status(ParamError::kBadRequest));
  // Halves of two different ids.
  const auto other = can::param_set_requests(param_id("controller.wn_hz"), 30.0, true);
  const auto mixed = ask(f, {reqs[0], other[1]});
  ASSERT_EQ(mixed.size(), 2U);
  EXPECT_EQ(mixed[1].status, status(ParamError::kBadRequest));
  const ParamServiceCounters& c = f.firmware->params().counters();
  EXPECT_EQ(c.refused_out_of_range, 2U);
  EXPECT_EQ(c.refused_unsafe_mode, 1U);
  EXPECT_EQ(f.firmware->param_link().counters().bad_requests, 2U);
  EXPECT_EQ(f.firmware->params().counters().applied, 0U);
  EXPECT_EQ(f.firmware->mode(), Mode::kStabilize);
}

TEST(FirmwareParamCan, InCageAKeyThatIsNotLiveIsSetAndAWrongTypeRefused) {
  FirmwareOnBoard f;
  ASSERT_TRUE(f.run_until(Mode::kStabilize, 400));
  can::CmdMode cage;
  cage.mode_req = static_cast<std::uint32_t>(Mode::kCage);
  for (int i = 0; i < 4 && f.firmware->mode() != Mode::kCage; ++i) {
    f.send_from_host(cage);
    f.run_ticks(kCanTicksPerS / 20);
  }
  ASSERT_EQ(f.firmware->mode(), Mode::kCage);
  EXPECT_EQ(set_over_can(f, param_id("controller.notch_azimuth.count"), 1.5, true).status,
            static_cast<std::uint32_t>(ParamError::kWrongType));
  EXPECT_EQ(f.firmware->params().counters().refused_wrong_type, 1U);
  EXPECT_EQ(set_over_can(f, param_id("plant.m_m_kg"), 15.0, true).status, 0U);
  EXPECT_EQ(f.firmware->config().model.m_m_kg, 15.0);
}

TEST(FirmwareParamCan, AFrameWithABadCrcIsAnsweredRefusedAndNeverActedOn) {
  FirmwareOnBoard f;
  ASSERT_TRUE(f.run_until(Mode::kStabilize, 400));
  const auto reqs = can::param_set_requests(param_id("controller.xi"), 0.9, true);
  f.send_from_host(reqs[0]);
  f.tick();
  can::RawFrame bad = f.host_tx.encode_next(reqs[1]);
  bad.data[0] ^= 0x5AU;
  const std::uint32_t bad_counter = can::e2e_p11_counter(bad.data);
  f.param_responses.clear();
  ASSERT_TRUE(f.board->host_can().send(can::to_hal(bad)).has_value());
  f.run_ticks(3);
  ASSERT_EQ(f.param_responses.size(), 1U);
  EXPECT_EQ(f.param_responses[0].op, static_cast<std::uint32_t>(ParamOp::kRefused));
  EXPECT_EQ(f.param_responses[0].status, static_cast<std::uint32_t>(ParamError::kBadRequest));
  EXPECT_EQ(f.param_responses[0].word, bad_counter);  // so its sender knows it for its own
  EXPECT_EQ(f.firmware->param_link().counters().refused_frames, 1U);
  EXPECT_NE(f.firmware->config().controller.xi, 0.9);
  EXPECT_EQ(f.firmware->receiver().counters_of<can::ParamReq>().bad_crc, 1U);
}

TEST(FirmwareParamCan, AFloodIsDroppedCountedAndSaidAndTheLoopStaysInStabilize) {
  FirmwareOnBoard f;
  ASSERT_TRUE(f.run_until(Mode::kStabilize, 400));
  f.param_responses.clear();
  // 40 requests before one tick: 16 read (the CAN budget), 8 queued, 8 dropped; then the rest.
  for (int i = 0; i < 40; ++i) {
    f.send_from_host(can::param_request(ParamOp::kInfo));
  }
  f.run_ticks(60);
  const ParamLinkCounters& c = f.firmware->param_link().counters();
  EXPECT_EQ(c.requests, 40U);
  EXPECT_GT(c.dropped, 0U);
  EXPECT_EQ(c.answered + c.dropped, 40U);
  EXPECT_EQ(f.param_responses.size(), c.answered);
  bool said = false;
  for (const can::ParamRsp& r : f.param_responses) {
    said = said || r.dropped;
  }
  EXPECT_TRUE(said);
  EXPECT_EQ(f.firmware->mode(), Mode::kStabilize);
}

TEST(FirmwareParamCan, RefusalsAreAnsweredAtMostOnceEveryTenMilliseconds) {
  FirmwareOnBoard f;
  ASSERT_TRUE(f.run_until(Mode::kStabilize, 400));
  f.param_responses.clear();
  // A babbling node: a bad-CRC GMB_ParamReq every tick for 0.1 s (200 frames).
  for (int i = 0; i < 200; ++i) {
    can::RawFrame bad = f.host_tx.encode_next(can::param_request(ParamOp::kInfo));
    bad.data[0] ^= 0x5AU;
    ASSERT_TRUE(f.board->host_can().send(can::to_hal(bad)).has_value());
    f.tick();
  }
  f.run_ticks(30);
  const ParamLinkCounters& c = f.firmware->param_link().counters();
  EXPECT_EQ(c.refused_frames, 200U);
  EXPECT_EQ(f.param_responses.size(), c.answered);
  EXPECT_LE(c.answered, 11U);  // one per 20 ticks
  EXPECT_GE(c.answered, 9U);
  EXPECT_EQ(c.answered + c.refusals_unanswered, 200U);
  // The next good request's answer says that some were not answered.
  f.param_responses.clear();
  f.send_from_host(can::param_request(ParamOp::kInfo));
  f.run_ticks(3);
  ASSERT_EQ(f.param_responses.size(), 1U);
  EXPECT_TRUE(f.param_responses[0].dropped);
  EXPECT_EQ(f.firmware->mode(), Mode::kStabilize);
}

TEST(FirmwareParamCan, RevertReturnsToTheStartConfigAndSaveAnswersFromTheStore) {
  sim::FlashSlots flash;
  FirmwareOnBoard f(sim::default_config(), nullptr, &flash);
  ASSERT_TRUE(f.run_until(Mode::kStabilize, 400));
  const std::uint16_t id = param_id("controller.wn_elevation_hz");
  ASSERT_EQ(set_over_can(f, id, 57.0, true).status, 0U);
  const can::ParamRsp saved = ask_and_wait(f, can::param_request(ParamOp::kSave));
  EXPECT_EQ(saved.op, static_cast<std::uint32_t>(ParamOp::kSave));
  EXPECT_EQ(saved.status, 0U);
  EXPECT_EQ(f.firmware->param_link().counters().saves, 1U);
  const can::ParamRsp reverted = ask_one(f, can::param_request(ParamOp::kRevert));
  EXPECT_EQ(reverted.status, 0U);
  EXPECT_EQ(f.firmware->config().controller.wn_e_hz, 0.0);
  // The saved set runs at the next start.
  FirmwareOnBoard g(sim::default_config(), nullptr, &flash);
  EXPECT_EQ(g.firmware->store_status(), StoreStatus::kLoaded);
  EXPECT_EQ(g.firmware->config().controller.wn_e_hz, 57.0);
  // Without a store, a save is refused with its reason.
  FirmwareOnBoard h;
  ASSERT_TRUE(h.run_until(Mode::kStabilize, 400));
  EXPECT_EQ(ask_and_wait(h, can::param_request(ParamOp::kSave)).status,
            static_cast<std::uint32_t>(ParamError::kStoreFailed));
}

}  // namespace
}  // namespace gimbal::fw
