#include "gimbal/estimator/warm_start.hpp"

#include <cmath>

namespace gimbal::est {

BiasPrior warm_start_prior(const SavedBias& saved, double now_s, double temperature_c,
                           const EkfConfig& filter) {
  const WarmStartModel& model = filter.warm_start;
  BiasPrior p;
  p.sigma_rad_s = filter.bias_prior_rad_s;  // cold, until an axis earns better
  const double age_s = now_s - saved.time_s;
  const double d_temp_k = temperature_c - saved.temperature_c;
  if (!std::isfinite(age_s) || !(age_s >= 0.0) || !(age_s <= model.max_age_s) ||
      !std::isfinite(d_temp_k) || !saved.bias_rad_s.allFinite() || !saved.sigma_rad_s.allFinite() ||
      !model.repeatability_rad_s.allFinite() || !model.temperature_rad_s_per_k.allFinite()) {
    return p;
  }
  // The DTG's axes only: x is the INS side of eq. (4), another instrument's error.
  for (int i = 1; i < 3; ++i) {
    const double sigma_bi = filter.bias_instability_rad_s[i];
    const double tau_bi = filter.bias_instability_tau_s[i];
    const double drift_var =
        tau_bi > 0.0 ? 2.0 * sigma_bi * sigma_bi * (1.0 - std::exp(-age_s / tau_bi)) : 0.0;
    const double temp = model.temperature_rad_s_per_k[i] * d_temp_k;
    const double var = saved.sigma_rad_s[i] * saved.sigma_rad_s[i] +
                       model.repeatability_rad_s[i] * model.repeatability_rad_s[i] + drift_var +
                       temp * temp;
    const double sigma = std::sqrt(var);
    if (std::isfinite(sigma) && sigma < filter.bias_prior_rad_s[i]) {
      p.bias_rad_s[i] = saved.bias_rad_s[i];
      p.sigma_rad_s[i] = sigma;
      p.warm[i] = true;
    }
  }
  return p;
}

}  // namespace gimbal::est
