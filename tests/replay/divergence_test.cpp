// The replay re-aligns when the firmware would (HealthConfig::divergence_consecutive gated or
// high-NIS fusions in a row): replay_estimator_fuzz's est_dtg_jump_never_realigned, where one
// GMB_EstDtg with a wrong increment left every later fusion gated and the replay never aligned
// again, so one frame cost the rest of the capture.
#include <gtest/gtest.h>

#include <cstdint>

#include "gimbal/drivers/can/messages.hpp"
#include "gimbal/estimator/ekf_config.hpp"
#include "gimbal/replay/capture_input.hpp"
#include "gimbal/replay/estimator_replay.hpp"
#include "replay_support.hpp"

namespace gimbal::replay {
namespace {

using namespace test;  // NOLINT(google-build-using-namespace): the tests' helpers
namespace can = drivers::can;

TEST(ReplayDivergence, AWrongDtgIncrementCostsAFewFusionsNotTheRestOfTheCapture) {
  LoadedCapture clean = load_file("paper_seed1_10s.log");
  LoadedCapture c = clean;
  auto base = replay_estimator(clean, default_firmware_config());
  ASSERT_TRUE(base) << base.error();
  ASSERT_EQ(base->divergence_realigns, 0U);

  std::size_t seen = 0;
  for (LoadedCapture::Frame& f : c.frames) {
    can::EstDtg d;
    if (f.id == can::EstDtg::kId && decode(f, d) && seen++ == 600) {  // 3 s in
      d.dtheta_q_rad += 1.8 * est::units::kDeg;
      encode_into(f, d);
      break;
    }
  }
  auto r = replay_estimator(c, default_firmware_config());
  ASSERT_TRUE(r) << r.error();
  const fw::FirmwareConfig fc = default_firmware_config();
  EXPECT_GE(r->gated, fc.health.divergence_consecutive);
  EXPECT_EQ(r->divergence_realigns, 1U);
  EXPECT_EQ(r->aligns, 2U);
  EXPECT_TRUE(r->states.back().aligned);
  // The fusions lost: the gated ones before the re-alignment and the re-alignment's step.
  EXPECT_GE(r->fused + fc.health.divergence_consecutive + 2, base->fused);
}

}  // namespace
}  // namespace gimbal::replay
