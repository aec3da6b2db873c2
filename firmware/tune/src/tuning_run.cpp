#include "gimbal/firmware/tune/tuning_run.hpp"

#include <cmath>

namespace gimbal::fw {

namespace {

bool positive(double x) { return std::isfinite(x) && x > 0.0; }

}  // namespace

bool valid(const TuneLimits& l) {
  return positive(l.max_amplitude_N_m) && l.max_amplitude_N_m <= kTuneAmplitudeCeiling_N_m &&
         positive(l.max_duration_s) && positive(l.max_torque_N_m) &&
         l.max_torque_N_m <= kTuneTorqueCeiling_N_m && positive(l.max_joint_rate_rad_s) &&
         l.max_joint_rate_rad_s <= kTuneJointRateCeiling_rad_s && positive(l.max_excursion_rad) &&
         std::isfinite(l.taper_s) && l.taper_s >= 0.0;
}

const char* to_string(TuneRefusal r) {
  switch (r) {
    case TuneRefusal::kNone:
      return "none";
    case TuneRefusal::kBusy:
      return "a run is going";
    case TuneRefusal::kAmplitude:
      return "amplitude above the limit";
    case TuneRefusal::kDuration:
      return "duration above the limit";
    case TuneRefusal::kExcitation:
      return "excitation refused";
  }
  return "unknown";
}

const char* to_string(TuneAbort a) {
  switch (a) {
    case TuneAbort::kNone:
      return "none";
    case TuneAbort::kTorque:
      return "torque limit";
    case TuneAbort::kJointRate:
      return "joint-rate limit";
    case TuneAbort::kExcursion:
      return "joint-angle limit";
  }
  return "unknown";
}

bool TuningRun::configure(const TuneLimits& limits, double inner_rate_hz) {
  if (!valid(limits) || !positive(inner_rate_hz)) {
    return false;
  }
  limits_ = limits;
  inner_rate_hz_ = inner_rate_hz;
  active_ = false;
  return true;
}

TuneRefusal TuningRun::start(const TuneRequest& r, double joint_angle_rad) {
  if (active_) {
    return TuneRefusal::kBusy;
  }
  if (!positive(r.amplitude_N_m) || r.amplitude_N_m > limits_.max_amplitude_N_m) {
    return TuneRefusal::kAmplitude;
  }
  if (!(r.duration_s <= limits_.max_duration_s)) {
    return TuneRefusal::kDuration;
  }
  const ctl::ExcitationConfig c{.kind = r.kind,
                                .amplitude_N_m = r.amplitude_N_m,
                                .f_start_hz = r.f_start_hz,
                                .f_end_hz = r.f_end_hz,
                                .duration_s = r.duration_s,
                                .taper_s = limits_.taper_s,
                                .sample_rate_hz = inner_rate_hz_,
                                .period_samples = limits_.multisine_period_samples};
  excitation_status_ = excitation_.configure(c);
  if (excitation_status_ != ctl::ExcitationStatus::kOk || !std::isfinite(joint_angle_rad)) {
    return TuneRefusal::kExcitation;
  }
  request_ = r;
  start_angle_rad_ = joint_angle_rad;
  active_ = true;
  ++runs_;
  last_abort_ = TuneAbort::kNone;
  return TuneRefusal::kNone;
}

TuneTick TuningRun::step(double loop_torque_N_m, double joint_rate_rad_s, double joint_angle_rad) {
  TuneTick t;
  if (!active_) {
    return t;
  }
  const double x = excitation_.next();
  // A non-finite reading fails its limit: the run cannot tell it is inside.
  if (!(std::abs(loop_torque_N_m + x) <= limits_.max_torque_N_m)) {
    t.abort = TuneAbort::kTorque;
  } else if (!(std::abs(joint_rate_rad_s) <= limits_.max_joint_rate_rad_s)) {
    t.abort = TuneAbort::kJointRate;
  } else if (!(std::abs(joint_angle_rad - start_angle_rad_) <= limits_.max_excursion_rad)) {
    t.abort = TuneAbort::kExcursion;
  }
  if (t.abort != TuneAbort::kNone) {
    active_ = false;
    ++aborts_;
    last_abort_ = t.abort;
    return t;
  }
  t.excitation_N_m = x;
  t.done = excitation_.done();
  active_ = !t.done;
  return t;
}

}  // namespace gimbal::fw
