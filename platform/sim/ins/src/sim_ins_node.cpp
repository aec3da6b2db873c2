#include "gimbal/platform/sim/sim_ins_node.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "gimbal/drivers/can/can_port.hpp"

namespace gimbal::sim {

namespace can = drivers::can;

namespace {

constexpr std::uint32_t kTagModulo = 1U << 20;

double wrap_two_pi(double a) {
  const double two_pi = 2.0 * std::numbers::pi;
  double w = std::fmod(a, two_pi);
  if (w < 0.0) {
    w += two_pi;
  }
  return w >= two_pi ? 0.0 : w;
}

}  // namespace

SimInsNode::SimInsNode(hal::CanBus& bus, const SimInsNodeConfig& config)
    : bus_(bus), config_(config) {}

std::uint64_t SimInsNode::validity_time_us(const gimbal::sim::InsSample& sample) const {
  const double t_ns =
      static_cast<double>(config_.scenario_epoch_ns) + std::max(0.0, sample.validity_time_s) * 1e9;
  return static_cast<std::uint64_t>(std::llround(t_ns / 1000.0));
}

hal::Status SimInsNode::put(const can::RawFrame& f) {
  hal::Status s = bus_.send(can::to_hal(f));
  ++(s ? counters_.frames_sent : counters_.send_failures);
  return s;
}

template <class Msg>
can::RawFrame SimInsNode::encode_next(const Msg& m, std::size_t i) {
  auto advance = [this, i] {
    counters_of_[i] = static_cast<std::uint8_t>((counters_of_[i] + 1U) % can::kCounterModulo);
  };
  if (!frozen_ && repeated_[i]) {
    advance();  // after a freeze: on from the value that was repeated
    repeated_[i] = false;
  }
  std::uint8_t saturated = 0;
  const can::RawFrame f = can::encode(m, counters_of_[i], &saturated);
  counters_.saturated += saturated;
  if (frozen_) {
    repeated_[i] = true;
  } else {
    advance();
  }
  return f;
}

hal::Status SimInsNode::send(const gimbal::sim::InsSample& sample) {
  ++counters_.samples;
  const std::uint64_t valid_us = validity_time_us(sample);
  const std::uint64_t tagged_us = valid_us > lag_us_ ? valid_us - lag_us_ : 0;
  const auto tag = static_cast<std::uint32_t>(tagged_us % kTagModulo);

  can::InsAttitude1 a1;
  a1.time_tag_us = tag;
  a1.roll_rad = sample.roll_rad;
  a1.pitch_rad = sample.pitch_rad;

  can::InsAttitude2 a2;
  a2.time_tag_us = tag;
  a2.heading_rad = wrap_two_pi(sample.yaw_rad);
  a2.attitude_valid = config_.attitude_valid;
  a2.heading_valid = config_.heading_valid;
  a2.rates_valid = config_.rates_valid;
  a2.time_synced = config_.time_synced;
  a2.aligned = config_.aligned;
  a2.degraded = config_.degraded;

  can::InsRates1 r1;
  r1.time_tag_us = tag;
  r1.p_rad_s = sample.w_b_0_b_rad_s.x();
  r1.q_rad_s = sample.w_b_0_b_rad_s.y();

  can::InsRates2 r2;
  r2.time_tag_us = tag;
  r2.r_rad_s = sample.w_b_0_b_rad_s.z();

  hal::Status first{};
  auto keep = [&first](hal::Status s) {
    if (!s && first) {
      first = s;
    }
  };
  keep(put(encode_next(a1, 0)));
  keep(put(encode_next(a2, 1)));
  keep(put(encode_next(r1, 2)));
  if (config_.send_rates2) {
    keep(put(encode_next(r2, 3)));
  }
  return first;
}

}  // namespace gimbal::sim
