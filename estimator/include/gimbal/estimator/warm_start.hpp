// The bias warm start (issue 16, deliverable 4; docs/estimator.md, "Warm start"): the prior a
// filter starts from when a converged bias estimate was saved at the last run.
//
// What is saved: the bias estimate b_s with its standard deviations sigma_s (the filter's own),
// the DTG temperature T_s and the time t_s. At the next start, at time t and temperature T, each
// axis's prior is b_s with
//
//   sigma^2 = sigma_s^2 + sigma_rep^2 + 2 sigma_bi^2 (1 - exp(-(t - t_s) / tau_bi))
//             + (k_T (T - T_s))^2
//
// sigma_rep: the bias's turn-on-to-turn-on repeatability (a DTG's fixed bias moves a little at
// every start); sigma_bi, tau_bi: the in-run bias instability (the filter's own config: two
// draws of a Gauss-Markov process that far apart differ by that variance); k_T: how much the
// bias may move per kelvin. Only the DTG's axes (y, z) start warm: x, the INS side of eq. (4),
// is the vehicle INS's error, which the gimbal's store does not own. A prior is not trusted,
// and the axis starts cold (b = 0 and the
// cold prior), when its sigma reaches the cold prior's, when the save is older than max_age_s,
// when the clock went backwards, or when anything is not finite. Portable, pure.
#pragma once

#include "gimbal/estimator/ekf_config.hpp"
#include "gimbal/estimator/rotation.hpp"
#include "gimbal/estimator/units.hpp"

namespace gimbal::est {

struct SavedBias {
  Vec3 bias_rad_s = Vec3::Zero();
  Vec3 sigma_rad_s = Vec3::Zero();
  double temperature_c = 0.0;
  double time_s = 0.0;  ///< on the clock the start's time is on (e.g. Unix time)
};

struct BiasPrior {
  Vec3 bias_rad_s = Vec3::Zero();
  Vec3 sigma_rad_s = Vec3::Zero();
  bool warm[3] = {false, false, false};  ///< per axis: from the save (else cold)
};

/// The prior of the header; `filter` gives the cold prior, the bias instability and the
/// warm-start model (EkfConfig::warm_start).
[[nodiscard]] BiasPrior warm_start_prior(const SavedBias& saved, double now_s, double temperature_c,
                                         const EkfConfig& filter);

}  // namespace gimbal::est
