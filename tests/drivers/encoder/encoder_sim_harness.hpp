// The encoder driver on the simulated disks: three joints with their index angles, a
// trajectory sampled every 100 us and a poll every 500 us, as the firmware's loop would.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numbers>

#include "gimbal/drivers/encoder/encoder_driver.hpp"
#include "gimbal/drivers/encoder/quadrature.hpp"
#include "gimbal/platform/sim/sim_encoder_source.hpp"

namespace gimbal::drivers::encoder::testing {

constexpr double kPi = std::numbers::pi;
constexpr std::array<double, 3> kIndexAngle_rad = {0.3, -1.0, 0.2};
constexpr std::array<std::int8_t, 3> kDirection = {1, -1, 1};
constexpr std::uint32_t kLines = 10000;
constexpr double kStep_rad = 2.0 * kPi / (4.0 * kLines);

using Trajectory = std::function<std::array<double, 3>(double t_s)>;

/// Base at the maximum speed (2 rev/s), azimuth and elevation swinging through their index.
inline std::array<double, 3> max_speed_trajectory(double t_s) {
  return {4.0 * kPi * t_s, -1.0 + 1.0 * std::sin(11.0 * t_s),
          0.2 + 0.5 * std::sin(2.0 * kPi * 2.0 * t_s)};
}
inline std::array<double, 3> max_speed_rates(double t_s) {
  return {4.0 * kPi, 11.0 * std::cos(11.0 * t_s),
          0.5 * 2.0 * kPi * 2.0 * std::cos(2.0 * kPi * 2.0 * t_s)};
}

inline sim::SimEncoderConfig sim_config() {
  sim::SimEncoderConfig c;
  for (std::size_t i = 0; i < 3; ++i) {
    c.channels[i].lines_per_rev = kLines;
    c.channels[i].direction = kDirection[i];
    c.channels[i].index_angle_rad = kIndexAngle_rad[i];
  }
  return c;
}

inline EncoderDriverConfig driver_config() {
  EncoderDriverConfig c;
  for (std::size_t i = 0; i < 3; ++i) {
    c.encoders[i].lines_per_rev = kLines;
    c.encoders[i].direction = kDirection[i];
    c.encoders[i].offset_rad = kIndexAngle_rad[i];
    c.encoders[i].index_ab_state = 2;  // the simulated disk gates its index to AB = 10
  }
  return c;
}

class Harness {
 public:
  static constexpr std::uint64_t kSimStep_ns = 100'000;
  static constexpr int kStepsPerPoll = 5;

  explicit Harness(Trajectory trajectory = max_speed_trajectory,
                   sim::SimEncoderConfig sim = sim_config(),
                   EncoderDriverConfig driver = driver_config())
      : trajectory_(std::move(trajectory)), sim_(std::move(sim)), driver_(sim_, driver) {
    const auto a0 = trajectory_(t_s());
    sim_.reset(t_ns_, a0);
    EXPECT_TRUE(driver_.init(t_ns_).has_value());
  }

  /// Advances to t_end_ns; polls every kStepsPerPoll steps when polling is on, and calls
  /// check after each poll.
  void run_until(std::uint64_t t_end_ns, const std::function<void()>& check = {},
                 bool polling = true) {
    while (t_ns_ < t_end_ns) {
      t_ns_ += kSimStep_ns;
      sim_.advance(t_ns_, trajectory_(t_s()));
      if (polling && ++steps_ % kStepsPerPoll == 0) {
        last_poll_ = driver_.poll(t_ns_);
        if (check) {
          check();
        }
      }
    }
  }

  /// Angle error of a joint now, in counts (truth wrapped as the reading is).
  [[nodiscard]] double error_counts(Joint j) const {
    const auto i = static_cast<std::size_t>(j);
    return wrap_pi(driver_.reading(j).angle_rad - trajectory_(t_s())[i]) / kStep_rad;
  }

  [[nodiscard]] double t_s() const { return static_cast<double>(t_ns_) * 1e-9; }
  [[nodiscard]] std::uint64_t t_ns() const { return t_ns_; }
  sim::SimEncoderSource& sim() { return sim_; }
  EncoderDriver& driver() { return driver_; }
  [[nodiscard]] const hal::Status& last_poll() const { return last_poll_; }

 private:
  Trajectory trajectory_;
  sim::SimEncoderSource sim_;
  EncoderDriver driver_;
  std::uint64_t t_ns_ = 1'000'000'000;
  std::uint64_t steps_ = 0;
  hal::Status last_poll_{};
};

constexpr std::array<Joint, 3> kJoints = {Joint::kBase, Joint::kAzimuth, Joint::kElevation};

}  // namespace gimbal::drivers::encoder::testing
