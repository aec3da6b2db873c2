// INS latency compensation in the paper scenario. With 20 ms of INS
// latency, fusing each message at the last step (the paper's way) pairs a vehicle attitude
// 20 ms old with the encoder angles of now, and the pitch-bias (y) error RMS over the last
// 60 s rises (an independent model saw 8 -> 14 deg/h); fused at its validity time from the
// history it must come back within 10 % of the no-latency figure. Medians over 6 seeds of
// 120 s (docs/firmware/estimation.md has the figures).
//
// Under the sanitizer preset (GIMBAL_TEST_REDUCED=1) the 120-s runs are too slow and a shorter
// run would measure the convergence, not the steady state: the figure tests skip there, saying
// so; the config tests run everywhere.
#include <gtest/gtest.h>

#include <cstdlib>

#include "gimbal/closed_loop/monte_carlo.hpp"

namespace gimbal::sim::closed_loop {
namespace {

bool reduced() { return std::getenv("GIMBAL_TEST_REDUCED") != nullptr; }

const std::vector<std::uint64_t> kSeeds = {1, 2, 3, 4, 5, 6};

double median_bias_rms_y(double latency_s, bool compensation) {
  sim::SimConfig c = sim::default_config();
  c.sensors.ins.latency_s = latency_s;
  c.fusion.latency_compensation = compensation;
  auto r = run_monte_carlo(c, kSeeds, {2, {}});
  EXPECT_TRUE(r.has_value()) << r.error();
  if (!r) {
    return 0.0;
  }
  return summarize(*r).median.bias_error_rms_y_deg_h;
}

struct Figures {
  double no_latency = 0.0;
  double uncompensated = 0.0;
  double compensated = 0.0;
};

const Figures& figures() {
  static const Figures f = [] {
    Figures out;
    out.no_latency = median_bias_rms_y(0.0, true);
    out.uncompensated = median_bias_rms_y(0.020, false);
    out.compensated = median_bias_rms_y(0.020, true);
    std::printf(
        "pitch-bias error RMS, last 60 s, median of %zu seeds: no latency %.3f, 20 ms "
        "uncompensated %.3f, 20 ms compensated %.3f deg/h\n",
        kSeeds.size(), out.no_latency, out.uncompensated, out.compensated);
    return out;
  }();
  return f;
}

#define SKIP_IF_REDUCED()                                                                     \
  if (reduced()) {                                                                            \
    GTEST_SKIP() << "figure defined over 120-s runs of 6 seeds; checked by the release run, " \
                    "not the sanitizer run";                                                  \
  }

// Both halves in one test, so that the 18 runs are made once.
TEST(LatencyCompensation, UncompensatedPitchBiasErrorRisesAndCompensatedComesBackWithin10Pct) {
  SKIP_IF_REDUCED();
  const Figures& f = figures();
  ASSERT_GT(f.no_latency, 0.0);
  // The rise the deliverable is about: well outside the 10 % band the compensation must meet
  // (measured 7.3 -> 16.1 deg/h).
  EXPECT_GT(f.uncompensated, 1.3 * f.no_latency);
  // The recovery (measured 7.30 against 7.28 deg/h).
  EXPECT_LE(f.compensated, 1.1 * f.no_latency);
  EXPECT_GE(f.compensated, 0.9 * f.no_latency);
}

TEST(FusionConfig, DefaultsAreCompensationOnWith32Steps) {
  const sim::SimConfig c = sim::default_config();
  EXPECT_TRUE(c.fusion.latency_compensation);
  EXPECT_EQ(c.fusion.history_steps, 32U);
  const std::string text = sim::to_toml(c);
  EXPECT_NE(text.find("[fusion]"), std::string::npos) << text;
  EXPECT_NE(text.find("history_steps = 32"), std::string::npos) << text;
}

TEST(FusionConfig, KeysLoadAndRoundTrip) {
  const auto c =
      sim::load_config_string("[fusion]\nlatency_compensation = false\nhistory_steps = 8\n");
  ASSERT_TRUE(c.has_value()) << c.error();
  EXPECT_FALSE(c->fusion.latency_compensation);
  EXPECT_EQ(c->fusion.history_steps, 8U);
  const auto back = sim::load_config_string(sim::to_toml(*c));
  ASSERT_TRUE(back.has_value()) << back.error();
  EXPECT_EQ(back->fusion, c->fusion);
}

TEST(FusionConfig, RefusesAHistoryOutOfRangeOrShorterThanTheLatency) {
  const auto zero = sim::load_config_string("[fusion]\nhistory_steps = 0\n");
  ASSERT_FALSE(zero.has_value());
  EXPECT_NE(zero.error().find("fusion.history_steps"), std::string::npos) << zero.error();
  EXPECT_FALSE(sim::load_config_string("[fusion]\nhistory_steps = 65\n").has_value());
  // 4 steps of 5 ms do not reach a 20-ms-old message at the next tick; 5 do.
  const auto short_history =
      sim::load_config_string("[sensors.ins]\nlatency_s = 0.02\n[fusion]\nhistory_steps = 4\n");
  ASSERT_FALSE(short_history.has_value());
  EXPECT_NE(short_history.error().find("must cover sensors.ins.latency_s"), std::string::npos)
      << short_history.error();
  EXPECT_TRUE(
      sim::load_config_string("[sensors.ins]\nlatency_s = 0.02\n[fusion]\nhistory_steps = 5\n")
          .has_value());
  // Without compensation the history is not used.
  EXPECT_TRUE(sim::load_config_string("[sensors.ins]\nlatency_s = 0.02\n[fusion]\n"
                                      "latency_compensation = false\nhistory_steps = 1\n")
                  .has_value());
}

}  // namespace
}  // namespace gimbal::sim::closed_loop
