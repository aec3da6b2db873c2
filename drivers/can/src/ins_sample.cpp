#include "gimbal/drivers/can/ins_sample.hpp"

#include <algorithm>

namespace gimbal::drivers::can {

bool InsSampleAssembler::poll(const GimbalReceiver& rx, InsSample& out) {
  const auto& a1 = rx.latest<InsAttitude1>();
  const auto& a2 = rx.latest<InsAttitude2>();
  const auto& r1 = rx.latest<InsRates1>();
  const auto& r2 = rx.latest<InsRates2>();
  if (!a1.valid || !a2.valid || !r1.valid) {
    return false;
  }
  const std::uint64_t t = a1.validity_time_us;
  if (a2.validity_time_us != t || r1.validity_time_us != t) {
    return false;
  }
  if (have_published_ && t <= last_published_us_) {
    return false;
  }
  InsSample s;
  s.validity_time_us = t;
  s.rx_time_us = std::max({a1.rx_time_us, a2.rx_time_us, r1.rx_time_us});
  s.roll_rad = a1.value.roll_rad;
  s.pitch_rad = a1.value.pitch_rad;
  s.heading_rad = a2.value.heading_rad;
  s.p_rad_s = r1.value.p_rad_s;
  s.q_rad_s = r1.value.q_rad_s;
  s.r_valid = r2.valid && r2.validity_time_us == t;
  if (s.r_valid) {
    s.r_rad_s = r2.value.r_rad_s;
    s.rx_time_us = std::max(s.rx_time_us, r2.rx_time_us);
  }
  s.attitude_valid = a2.value.attitude_valid;
  s.heading_valid = a2.value.heading_valid;
  s.rates_valid = a2.value.rates_valid;
  s.time_synced = a2.value.time_synced;
  s.aligned = a2.value.aligned;
  s.degraded = a2.value.degraded;
  out = s;
  last_published_us_ = t;
  have_published_ = true;
  ++published_;
  return true;
}

bool InsSampleAssembler::complete_r(const GimbalReceiver& rx, InsSample& s) {
  const auto& r2 = rx.latest<InsRates2>();
  if (s.r_valid || !r2.valid || r2.validity_time_us != s.validity_time_us) {
    return false;
  }
  s.r_rad_s = r2.value.r_rad_s;
  s.r_valid = true;
  s.rx_time_us = std::max(s.rx_time_us, r2.rx_time_us);
  return true;
}

}  // namespace gimbal::drivers::can
