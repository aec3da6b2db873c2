#include "gimbal/closed_loop/monte_carlo.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <thread>

#include "gimbal/closed_loop/los_metrics.hpp"

namespace gimbal::sim::closed_loop {

std::expected<std::vector<RunSummary>, std::string> run_monte_carlo(
    const sim::SimConfig& config, const std::vector<std::uint64_t>& seeds,
    const MonteCarloOptions& options) {
  std::vector<RunSummary> results(seeds.size());
  std::vector<std::string> errors(seeds.size());
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0};
  std::mutex progress_mutex;
  auto worker = [&] {
    for (std::size_t i = next++; i < seeds.size(); i = next++) {
      sim::SimConfig c = config;
      c.scenario.seed = seeds[i];
      auto r = run_closed_loop(c);
      if (r) {
        results[i] = r->summary;
      } else {
        errors[i] = r.error();
      }
      const std::size_t n = ++done;
      if (options.progress) {
        const std::lock_guard lock(progress_mutex);
        options.progress(n, seeds.size());
      }
    }
  };
  const unsigned threads =
      std::max(1U, std::min<unsigned>(options.threads, static_cast<unsigned>(seeds.size())));
  std::vector<std::thread> pool;
  pool.reserve(threads);
  for (unsigned i = 0; i < threads; ++i) {
    pool.emplace_back(worker);
  }
  for (auto& t : pool) {
    t.join();
  }
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    if (!errors[i].empty()) {
      return std::unexpected("seed " + std::to_string(seeds[i]) + ": " + errors[i]);
    }
  }
  return results;
}

SummaryStats summarize(const std::vector<RunSummary>& runs) {
  SummaryStats st;
  if (runs.empty()) {
    return st;
  }
  st.median = runs.front();
  st.p95 = runs.front();
  // Applies f to each run and stores the median / 95th percentile through the member pointer.
  auto stat = [&](double RunSummary::*m, bool magnitude) {
    std::vector<double> v;
    v.reserve(runs.size());
    for (const auto& r : runs) {
      v.push_back(magnitude ? std::abs(r.*m) : r.*m);
    }
    st.median.*m = percentile(v, 0.5);
    st.p95.*m = percentile(std::move(v), 0.95);
  };
  // Drift components are signed per run; their statistics are of the magnitudes.
  stat(&RunSummary::los_drift_az_deg, true);
  stat(&RunSummary::los_drift_el_deg, true);
  stat(&RunSummary::los_drift_total_deg, false);
  stat(&RunSummary::los_drift_max_deg, false);
  stat(&RunSummary::bias_error_rms_y_deg_h, false);
  stat(&RunSummary::bias_error_rms_z_deg_h, false);
  stat(&RunSummary::bias_convergence_y_s, false);
  stat(&RunSummary::bias_convergence_z_s, false);
  stat(&RunSummary::los_jitter_rms_urad, false);
  stat(&RunSummary::los_jitter_az_rms_urad, false);
  stat(&RunSummary::los_jitter_el_rms_urad, false);
  stat(&RunSummary::torque_rms_a_N_m, false);
  stat(&RunSummary::torque_rms_e_N_m, false);
  stat(&RunSummary::attitude_error_max_deg, false);
  stat(&RunSummary::elevation_max_abs_deg, false);
  stat(&RunSummary::gimbal_lock_s, false);
  stat(&RunSummary::sim_s, false);
  stat(&RunSummary::wall_s, false);
  for (std::size_t i = 0; i < kJitterTones_rad_s.size(); ++i) {
    for (auto arr : {&RunSummary::jitter_tone_az_urad, &RunSummary::jitter_tone_el_urad,
                     &RunSummary::base_tone_az_urad, &RunSummary::base_tone_el_urad}) {
      std::vector<double> v;
      v.reserve(runs.size());
      for (const auto& r : runs) {
        v.push_back((r.*arr)[i]);
      }
      (st.median.*arr)[i] = percentile(v, 0.5);
      (st.p95.*arr)[i] = percentile(std::move(v), 0.95);
    }
  }
  return st;
}

}  // namespace gimbal::sim::closed_loop
