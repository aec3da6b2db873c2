// The estimator replay never reports a final estimate as if all went well when it did not: a
// capture without INS, one that never aligns, one whose every frame fails its CRC, each is an
// error that says why, with the receivers' verdicts counted in the report on that path too.
#include <gtest/gtest.h>

#include <string>

#include "gimbal/drivers/can/messages.hpp"
#include "gimbal/replay/capture_input.hpp"
#include "gimbal/replay/estimator_replay.hpp"
#include "replay_support.hpp"

namespace gimbal::replay {
namespace {

using namespace test;  // NOLINT(google-build-using-namespace): the tests' helpers
namespace can = drivers::can;

bool is_ins(const LoadedCapture::Frame& f) {
  return f.id >= can::InsAttitude1::kId && f.id <= can::InsRates2::kId;
}

TEST(ReplayVerdict, EveryFrameFailingItsCrcIsCountedOnTheErrorPath) {
  LoadedCapture c = load_file("paper_seed1_10s.log");
  std::uint32_t ins = 0;
  std::uint32_t host = 0;
  for (LoadedCapture::Frame& f : c.frames) {
    f.data[7] ^= 0x5AU;  // a data byte: every frame now fails its CRC
    (is_gimbal_rx_id(f.id) ? ins : host) += 1;
  }
  find_clock_offset(c);
  auto r = replay_estimator(c, default_firmware_config());
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().find("no complete estimator step"), std::string::npos) << r.error();
  EXPECT_EQ(c.report.ins_rx.bad_crc, ins);
  EXPECT_EQ(c.report.host_rx.bad_crc, host);
  const std::string text = c.report.text();
  const std::string n = std::to_string(host);
  EXPECT_NE(text.find("0 accepted, " + n + " rejected (CRC " + n + ","), std::string::npos) << text;
}

TEST(ReplayVerdict, ACaptureWithoutInsIsAnErrorNotASigmaOfZero) {
  LoadedCapture c = load_file("paper_seed1_10s.log");
  std::erase_if(c.frames, is_ins);
  find_clock_offset(c);
  auto r = replay_estimator(c, default_firmware_config());
  ASSERT_FALSE(r) << "final sigma " << r->states.back().bias_sigma_deg_h[1];
  EXPECT_NE(r.error().find("no usable INS sample"), std::string::npos) << r.error();
}

TEST(ReplayVerdict, InsThatIsAlwaysStaleNeverAlignsAndSaysSo) {
  LoadedCapture c = load_file("paper_seed1_10s.log");
  for (LoadedCapture::Frame& f : c.frames) {
    if (is_ins(f)) {
      f.time_us += 200'000U;  // every INS frame 200 ms after its validity: stale
    }
  }
  auto r = replay_estimator(c, default_firmware_config());
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().find("no usable INS sample"), std::string::npos) << r.error();
  EXPECT_GT(c.report.ins_rx.stale, 7000U);
}

TEST(ReplayVerdict, AGoodCaptureHasNoProblems) {
  LoadedCapture c = load_file("paper_seed1_10s.log");
  auto r = replay_estimator(c, default_firmware_config());
  ASSERT_TRUE(r) << r.error();
  EXPECT_TRUE(r->problems.empty());
  // The report carries the receivers' counters on the success path as before.
  EXPECT_GT(c.report.ins_rx.accepted, 8000U);
}

}  // namespace
}  // namespace gimbal::replay
