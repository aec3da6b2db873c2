#include "gimbal/firmware/ins/ins_input.hpp"

#include "gimbal/drivers/can/messages.hpp"
#include "gimbal/estimator/rotation.hpp"
#include "gimbal/estimator/units.hpp"

namespace gimbal::fw {

namespace can = drivers::can;

using est::units::kNsPerUs;

void InsInput::reset(std::uint64_t timeout_ns) {
  timeout_ns_ = timeout_ns;
  have_sample_ = false;
  have_r_ = false;
  queue_.clear();
  counters_ = InsInputCounters{};
}

void InsInput::poll(const can::GimbalReceiver& rx) {
  can::InsSample s;
  if (assembler_.poll(rx, s)) {
    ++counters_.samples;
    latest_ = s;
    have_sample_ = true;
    last_rx_ns_ = s.rx_time_us * kNsPerUs;
    if (!usable(s)) {
      ++counters_.unusable;
    } else {
      // Keep the newest: a full queue drops its oldest.
      if (queue_.push_back_dropping({.attitude = {s.roll_rad, s.pitch_rad, s.heading_rad},
                                     .validity_ns = s.validity_time_us * kNsPerUs,
                                     .rx_ns = s.rx_time_us * kNsPerUs})) {
        ++counters_.queue_overflows;
      }
    }
  }
  // INS_Rates2 is the sample's last frame: it may come a tick after the sample was published.
  if (have_sample_ && !latest_.r_valid) {
    (void)can::InsSampleAssembler::complete_r(rx, latest_);
  }
  if (have_sample_ && latest_.r_valid) {
    r_rad_s_ = latest_.r_rad_s;
    r_rx_ns_ = latest_.rx_time_us * kNsPerUs;
    have_r_ = true;
  }
}

bool InsInput::fresh(std::uint64_t now_ns) const {
  return have_sample_ && within_timeout(last_rx_ns_, now_ns);
}

InsNow InsInput::at(std::uint64_t now_ns) const {
  InsNow n;
  n.fresh = fresh(now_ns);
  n.rates_valid = n.fresh && latest_.rates_valid;
  if (n.rates_valid) {
    n.p_rad_s = latest_.p_rad_s;
    n.q_rad_s = latest_.q_rad_s;
    // r: the newest INS_Rates2 within the timeout (the sample before, until this one's
    // arrives); zero without one, as p and q without INS rates.
    if (have_r_ && within_timeout(r_rx_ns_, now_ns)) {
      n.r_rad_s = r_rad_s_;
    }
  }
  n.attitude_valid = n.fresh && usable(latest_);
  if (n.attitude_valid) {
    n.C_n_b = est::C_n_b_from_euler(latest_.roll_rad, latest_.pitch_rad, latest_.heading_rad);
  }
  return n;
}

std::uint64_t InsInput::rejected_total(const can::GimbalReceiver& rx) {
  std::uint64_t n = 0;
  n += rx.counters_of<can::InsAttitude1>().rejected();
  n += rx.counters_of<can::InsAttitude2>().rejected();
  n += rx.counters_of<can::InsRates1>().rejected();
  n += rx.counters_of<can::InsRates2>().rejected();
  return n;
}

}  // namespace gimbal::fw
