// The libgpiod adapter and the encoder driver on real kernel GPIO lines: a gpio-sim chip in
// the QEMU guest of tools/vcan/run-socketcan-tests (docs/platform/linux.md, "GPIO on a real
// kernel"). Edges are made by writing pull-up / pull-down to the sim lines' sysfs attributes;
// the kernel turns each into a line event with its own CLOCK_MONOTONIC timestamp.
//
// The chip is named by the environment (the guest's init sets it):
//   GIMBAL_GPIO_SIM_CHIP   the chip's name ("gpiochip0")
//   GIMBAL_GPIO_SIM_SYSFS  its sysfs folder, which holds sim_gpio<K>/pull
//   GIMBAL_GPIO_SIM_LINES  its line count (at least 9: A, B, index of three encoders)
// Without them every test fails, loudly: this binary is not in ctest, the guest runs it.
#include <gtest/gtest.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fcntl.h>
#include <initializer_list>
#include <numbers>
#include <optional>
#include <string>
#include <unistd.h>
#include <vector>

#include "gimbal/drivers/encoder/encoder_driver.hpp"
#include "gimbal/drivers/encoder/quadrature.hpp"
#include "gimbal/platform/linux/gpiod_edge_source.hpp"

namespace gimbal::platform::gpiod {
namespace {

namespace enc = drivers::encoder;

std::uint64_t monotonic_ns() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000'000U +
         static_cast<std::uint64_t>(ts.tv_nsec);
}

/// The gpio-sim chip of the environment, and its lines' pulls.
struct SimChip {
  std::string chip;
  std::string sysfs;
  unsigned lines = 0;

  static std::optional<SimChip> from_env() {
    const char* chip = std::getenv("GIMBAL_GPIO_SIM_CHIP");
    const char* sysfs = std::getenv("GIMBAL_GPIO_SIM_SYSFS");
    const char* lines = std::getenv("GIMBAL_GPIO_SIM_LINES");
    if (chip == nullptr || sysfs == nullptr || lines == nullptr) {
      return std::nullopt;
    }
    return SimChip{chip, sysfs, static_cast<unsigned>(std::strtoul(lines, nullptr, 10))};
  }

  /// Pulls line up (a rising edge if it was low) or down; false when the write fails.
  [[nodiscard]] bool pull(unsigned line, bool high) const {
    if (line >= lines) {
      ADD_FAILURE() << "line " << line << " is not on the chip (" << lines << " lines)";
      return false;
    }
    const std::string path = sysfs + "/sim_gpio" + std::to_string(line) + "/pull";
    const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
    if (fd < 0) {
      return false;
    }
    const char* text = high ? "pull-up" : "pull-down";
    const auto n = ::write(fd, text, std::char_traits<char>::length(text));
    ::close(fd);
    return n > 0;
  }

  [[nodiscard]] GpiodConfig config(std::initializer_list<unsigned> offsets) const {
    GpiodConfig c;
    for (unsigned o : offsets) {
      c.lines.push_back({chip, o});
    }
    return c;
  }
};

class GpioSim : public ::testing::Test {
 protected:
  void SetUp() override {
    auto c = SimChip::from_env();
    if (!c) {
      FAIL() << "no gpio-sim chip (GIMBAL_GPIO_SIM_* unset): run by tools/vcan/run-socketcan-tests";
    }
    sim = *c;
    ASSERT_GE(sim.lines, 9U) << "GIMBAL_GPIO_SIM_LINES: three encoders need 9 lines";
    ASSERT_EQ(::access((sim.sysfs + "/sim_gpio0/pull").c_str(), W_OK), 0)
        << "GIMBAL_GPIO_SIM_SYSFS=" << sim.sysfs << " is not a gpio-sim chip's folder (no "
        << "writable sim_gpio0/pull)";
    for (unsigned l = 0; l < sim.lines; ++l) {
      ASSERT_TRUE(sim.pull(l, false)) << "line " << l;  // every test starts from all low
    }
  }

  /// Reads until n events came or 2 s passed (a condition wait, not a timed sleep).
  static std::vector<hal::EdgeEvent> collect(GpiodEdgeSource& s, std::size_t n) {
    std::vector<hal::EdgeEvent> got;
    std::array<hal::EdgeEvent, 64> buf{};
    const std::uint64_t deadline = monotonic_ns() + 2'000'000'000U;
    while (got.size() < n && monotonic_ns() < deadline) {
      const auto r = s.read_events(buf);
      if (!r) {
        ADD_FAILURE() << "read_events: " << s.message();
        break;
      }
      got.insert(got.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(*r));
    }
    return got;
  }

  SimChip sim;
};

TEST_F(GpioSim, EdgesOfBothDirectionsOnBothLinesComeWithTheirKernelTimes) {
  GpiodEdgeSource s(sim.config({0, 1}));
  ASSERT_TRUE(s.open().has_value()) << s.message();
  std::uint64_t worst_latency_ns = 0;
  for (unsigned line : {0U, 1U}) {
    for (bool high : {true, false}) {
      const std::uint64_t made_ns = monotonic_ns();
      ASSERT_TRUE(sim.pull(line, high));
      const std::vector<hal::EdgeEvent> e = collect(s, 1);
      const std::uint64_t read_ns = monotonic_ns();
      ASSERT_EQ(e.size(), 1U) << "line " << line << (high ? " up" : " down");
      EXPECT_EQ(e[0].line, line);
      EXPECT_EQ(e[0].edge, high ? hal::Edge::kRising : hal::Edge::kFalling);
      // The firmware's clock (CLOCK_MONOTONIC): stamped after the edge was asked for and
      // before it was read.
      EXPECT_GE(e[0].time_ns, made_ns);
      EXPECT_LE(e[0].time_ns, read_ns);
      worst_latency_ns = std::max(worst_latency_ns, e[0].time_ns - made_ns);
      EXPECT_EQ(s.read_line(static_cast<std::uint8_t>(line)).value_or(!high), high);
    }
  }
  std::printf("gpio-sim: 4 edges, kernel stamp at most %.1f us after the pull was written\n",
              static_cast<double>(worst_latency_ns) * 1e-3);
}

TEST_F(GpioSim, ABusyLineAndAMissingLineAreRefusedWithTheLineNamed) {
  GpiodEdgeSource holder(sim.config({4}));
  ASSERT_TRUE(holder.open().has_value()) << holder.message();
  GpiodEdgeSource busy(sim.config({3, 4}));
  const hal::Status busy_open = busy.open();
  ASSERT_FALSE(busy_open.has_value());
  EXPECT_EQ(busy_open.error(), hal::Error::kUnavailable);
  EXPECT_NE(busy.message().find("chip '" + sim.chip + "' line 4"), std::string::npos)
      << busy.message();
  EXPECT_FALSE(busy.is_open());
  GpiodEdgeSource missing(sim.config({0, sim.lines + 100}));
  const hal::Status missing_open = missing.open();
  ASSERT_FALSE(missing_open.has_value());
  EXPECT_EQ(missing_open.error(), hal::Error::kUnavailable);
  EXPECT_NE(missing.message().find("line " + std::to_string(sim.lines + 100)), std::string::npos)
      << missing.message();
  // The first line it had requested is released again: another user gets it.
  GpiodEdgeSource again(sim.config({0}));
  EXPECT_TRUE(again.open().has_value()) << again.message();
}

/// Three encoders on lines 0..8 of the chip (A, B, index each), as the board's map has them.
struct EncodersOnSim {
  static enc::EncoderDriverConfig config(bool has_index, double max_speed_rad_s,
                                         std::uint32_t simultaneous_ns) {
    enc::EncoderDriverConfig c;
    for (auto& e : c.encoders) {
      e.has_index = has_index;
      e.lines_per_rev = 100;  // 400 counts a revolution
      e.max_speed_rad_s = max_speed_rad_s;
      e.simultaneous_ns = simultaneous_ns;
      e.glitch_filter_ns = 0;
    }
    return c;
  }

  EncodersOnSim(const SimChip& chip, const enc::EncoderDriverConfig& c)
      : sim(chip), source(chip.config({0, 1, 2, 3, 4, 5, 6, 7, 8})), driver(source, c) {}

  /// One x4 count of encoder e in direction dir (+1: A leads B): the one line that changes.
  [[nodiscard]] bool step(std::size_t e, int dir) {
    std::uint8_t& s = state[e];
    // Forward: 00 -> 10 -> 11 -> 01 -> 00 (quadrature.hpp).
    static constexpr std::array<std::uint8_t, 4> kForward = {0b10, 0b00, 0b11, 0b01};
    static constexpr std::array<std::uint8_t, 4> kBackward = {0b01, 0b11, 0b00, 0b10};
    const std::uint8_t next = dir > 0 ? kForward[s] : kBackward[s];
    const bool a_changes = ((s ^ next) & enc::kBitA) != 0;
    const unsigned line = static_cast<unsigned>(3 * e) + (a_changes ? 0U : 1U);
    const bool level = ((next & (a_changes ? enc::kBitA : enc::kBitB)) != 0);
    s = next;
    return sim.pull(line, level);
  }

  /// Polls until the driver took every edge made so far (or 2 s passed).
  [[nodiscard]] bool settle(std::size_t e, std::int64_t want_counts) {
    const std::uint64_t deadline = monotonic_ns() + 2'000'000'000U;
    while (monotonic_ns() < deadline) {
      if (!driver.poll(monotonic_ns())) {
        return false;
      }
      if (driver.channel(static_cast<enc::Joint>(e)).position_counts() == want_counts) {
        return true;
      }
    }
    return false;
  }

  const SimChip& sim;
  GpiodEdgeSource source;
  enc::EncoderDriver driver;
  std::array<std::uint8_t, 3> state{};
};

TEST_F(GpioSim, QuadratureAtAKnownPhaseDecodesToTheCountsInBothDirections) {
  EncodersOnSim e(sim, EncodersOnSim::config(false, 4.0 * std::numbers::pi, 1000));
  ASSERT_TRUE(e.source.open().has_value()) << e.source.message();
  ASSERT_TRUE(e.driver.init(monotonic_ns()).has_value());
  for (std::size_t enc_i = 0; enc_i < 3; ++enc_i) {
    std::int64_t want = 0;
    for (int i = 0; i < 10; ++i) {  // 10 counts forward, polled after each
      ASSERT_TRUE(e.step(enc_i, +1));
      ASSERT_TRUE(e.settle(enc_i, ++want)) << "encoder " << enc_i << " count " << want;
    }
    for (int i = 0; i < 14; ++i) {  // then 14 back, past the start
      ASSERT_TRUE(e.step(enc_i, -1));
      ASSERT_TRUE(e.settle(enc_i, --want)) << "encoder " << enc_i << " count " << want;
    }
    const enc::ChannelCounters& c = e.driver.counters(static_cast<enc::Joint>(enc_i));
    EXPECT_EQ(c.counts_forward, 10U);
    EXPECT_EQ(c.counts_backward, 14U);
    EXPECT_EQ(c.illegal_no_change + c.illegal_both_lines, 0U);
    EXPECT_EQ(e.driver.reading(static_cast<enc::Joint>(enc_i)).count, 400U - 4U);
  }
  EXPECT_EQ(e.driver.fault_total(), 0U);
}

TEST_F(GpioSim, TheIndexLatchesTheCountToZero) {
  EncodersOnSim e(sim, EncodersOnSim::config(true, 4.0 * std::numbers::pi, 1000));
  ASSERT_TRUE(e.source.open().has_value()) << e.source.message();
  ASSERT_TRUE(e.driver.init(monotonic_ns()).has_value());
  constexpr std::size_t kEl = 2;
  for (std::int64_t want = 1; want <= 7; ++want) {
    ASSERT_TRUE(e.step(kEl, +1));
    ASSERT_TRUE(e.settle(kEl, want));
  }
  EXPECT_FALSE(e.driver.reading(enc::Joint::kElevation).index_seen);
  EXPECT_FALSE(e.driver.reading(enc::Joint::kElevation).valid);  // not referenced yet
  ASSERT_TRUE(sim.pull(3 * kEl + 2, true));                      // the index pulse, at count 7
  ASSERT_TRUE(e.settle(kEl, 0));                                 // latched: this cell is count 0
  ASSERT_TRUE(sim.pull(3 * kEl + 2, false));
  for (std::int64_t want = 1; want <= 3; ++want) {
    ASSERT_TRUE(e.step(kEl, +1));
    ASSERT_TRUE(e.settle(kEl, want));
  }
  const enc::EncoderReading& r = e.driver.reading(enc::Joint::kElevation);
  EXPECT_TRUE(r.index_seen);
  EXPECT_TRUE(r.referenced);
  EXPECT_EQ(r.count, 3U);
  EXPECT_EQ(e.driver.counters(enc::Joint::kElevation).index_pulses, 1U);
}

TEST_F(GpioSim, BothLinesChangingAtOnceIsCountedIllegal) {
  // A 50 ms simultaneity window (legal at a 0.1 rad/s top speed): A then B written back to
  // back is "both lines at once" for the decoder, as a missed edge pair would be.
  EncodersOnSim e(sim, EncodersOnSim::config(false, 0.1, 50'000'000));
  ASSERT_TRUE(e.source.open().has_value()) << e.source.message();
  ASSERT_TRUE(e.driver.init(monotonic_ns()).has_value());
  ASSERT_TRUE(sim.pull(0, true));
  ASSERT_TRUE(sim.pull(1, true));  // 00 -> 11
  const std::uint64_t deadline = monotonic_ns() + 2'000'000'000U;
  while (e.driver.counters().events < 2 && monotonic_ns() < deadline) {
    ASSERT_TRUE(e.driver.poll(monotonic_ns()).has_value());
  }
  // The pair is held for the window, then judged.
  while (e.driver.counters(enc::Joint::kBase).illegal_both_lines == 0 &&
         monotonic_ns() < deadline) {
    ASSERT_TRUE(e.driver.poll(monotonic_ns()).has_value());
  }
  const enc::ChannelCounters& c = e.driver.counters(enc::Joint::kBase);
  EXPECT_EQ(c.illegal_both_lines, 1U);
  EXPECT_EQ(c.counts_forward + c.counts_backward, 0U);
  EXPECT_FALSE(e.driver.reading(enc::Joint::kBase).referenced);
  EXPECT_GE(e.driver.channel(enc::Joint::kBase).uncertainty_counts(), enc::kIllegalEdgeCounts);
}

TEST_F(GpioSim, PastTheKernelsSixteenEventsTheLossIsSeen) {
  // The adapter alone. 10 edges unread: all kept, no overflow counted.
  {
    GpiodEdgeSource s(sim.config({6}));
    ASSERT_TRUE(s.open().has_value()) << s.message();
    for (int i = 0; i < 10; ++i) {
      ASSERT_TRUE(sim.pull(6, i % 2 == 0));
    }
    EXPECT_EQ(collect(s, 10).size(), 10U);
    EXPECT_EQ(s.overflows(), 0U);
  }
  // 40 edges on one line, none read until the end. The v1 uAPI says nothing of a loss: a read
  // that finds the queue full (16) is counted as a possible overflow (a queue of exactly 16
  // would be counted too: the count errs on the side of a loss).
  {
    GpiodEdgeSource s(sim.config({6}));
    ASSERT_TRUE(s.open().has_value()) << s.message();
    for (int i = 0; i < 40; ++i) {
      ASSERT_TRUE(sim.pull(6, i % 2 == 0));
    }
    const std::vector<hal::EdgeEvent> got = collect(s, 40);
    std::printf("gpio-sim: 40 edges on one line unread: %zu read, overflows() %llu\n", got.size(),
                static_cast<unsigned long long>(s.overflows()));
    EXPECT_EQ(got.size(), GpiodEdgeSource::kKernelQueue);  // the v1 uAPI keeps the first 16
    EXPECT_GE(s.overflows(), 1U);
  }
  // The encoder driver: 40 counts unpolled (20 edges a line) leave the count unknown, never
  // silently wrong.
  ASSERT_TRUE(sim.pull(6, false));
  EncodersOnSim e(sim, EncodersOnSim::config(false, 4.0 * std::numbers::pi, 1000));
  ASSERT_TRUE(e.source.open().has_value()) << e.source.message();
  ASSERT_TRUE(e.driver.init(monotonic_ns()).has_value());
  for (int i = 0; i < 40; ++i) {
    ASSERT_TRUE(e.step(1, +1));
  }
  const std::uint64_t deadline = monotonic_ns() + 500'000'000U;
  while (monotonic_ns() < deadline) {
    ASSERT_TRUE(e.driver.poll(monotonic_ns()).has_value());
  }
  const enc::EncoderReading& r = e.driver.reading(enc::Joint::kAzimuth);
  std::printf(
      "gpio-sim: 40 counts unpolled: position %lld, source overflows %llu, "
      "fault %d, uncertainty %u\n",
      static_cast<long long>(e.driver.channel(enc::Joint::kAzimuth).position_counts()),
      static_cast<unsigned long long>(e.driver.counters().source_overflows),
      r.fault_since_index ? 1 : 0, r.uncertainty_counts);
  EXPECT_GE(e.driver.counters().source_overflows, 1U);
  EXPECT_TRUE(r.fault_since_index);
  EXPECT_FALSE(r.referenced);
  EXPECT_EQ(r.uncertainty_counts, enc::kCountLost);
}

TEST_F(GpioSim, TheDriversAngleFollowsATrajectoryWithinOneCount) {
  // A joint-angle trajectory (a sine of 60 counts, 0.94 rad, then back) driven onto the
  // elevation encoder's lines as its edge train, the driver polled as the loop would be.
  EncodersOnSim e(sim, EncodersOnSim::config(false, 4.0 * std::numbers::pi, 1000));
  ASSERT_TRUE(e.source.open().has_value()) << e.source.message();
  ASSERT_TRUE(e.driver.init(monotonic_ns()).has_value());
  constexpr int kSteps = 400;
  constexpr double kCountRad = 2.0 * std::numbers::pi / 400.0;
  std::int64_t at = 0;
  long long worst = 0;
  std::size_t edges = 0;
  const std::uint64_t t0 = monotonic_ns();
  for (int k = 0; k <= kSteps; ++k) {
    const auto target = static_cast<std::int64_t>(
        std::lround(60.0 * std::sin(2.0 * std::numbers::pi * k / kSteps)));
    while (at != target) {
      const int dir = target > at ? 1 : -1;
      ASSERT_TRUE(e.step(2, dir));
      at += dir;
      ++edges;
    }
    ASSERT_TRUE(e.driver.poll(monotonic_ns()).has_value());
    // What the driver read so far against where the shaft is: within one count.
    const double read_counts =
        e.driver.reading(enc::Joint::kElevation).continuous_angle_rad / kCountRad - 0.5;
    worst = std::max(worst, std::llabs(std::llround(read_counts) - at));
    EXPECT_LE(std::llabs(std::llround(read_counts) - at), 1) << "step " << k;
  }
  ASSERT_TRUE(e.settle(2, at));
  const double seconds = static_cast<double>(monotonic_ns() - t0) * 1e-9;
  std::printf(
      "gpio-sim: trajectory of %zu edges in %.2f s (%.0f edges/s in this guest), worst "
      "lag %lld counts\n",
      edges, seconds, static_cast<double>(edges) / seconds, static_cast<long long>(worst));
  EXPECT_EQ(e.driver.fault_total(), 0U);
}

}  // namespace
}  // namespace gimbal::platform::gpiod
