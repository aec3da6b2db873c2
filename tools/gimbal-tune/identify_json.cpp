#include "identify_json.hpp"

#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

namespace gimbal::tunecli {

namespace {

using Complexes = std::vector<std::complex<double>>;

nlohmann::json magnitude_db(const Complexes& h) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& z : h) {
    const double m = std::abs(z);
    a.push_back(m > 0.0 ? nlohmann::json(20.0 * std::log10(m)) : nlohmann::json(nullptr));
  }
  return a;
}

nlohmann::json phase_deg(const Complexes& h) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& z : h) {
    a.push_back(std::abs(z) > 0.0 ? nlohmann::json(std::arg(z) * 180.0 / std::numbers::pi)
                                  : nlohmann::json(nullptr));
  }
  return a;
}

}  // namespace

nlohmann::json finite_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nullptr; }

nlohmann::json margins_json(const tune::LoopMargins& m) {
  return {{"gain_margin_db", finite_or_null(m.gain_margin_db)},
          {"phase_crossover_hz", finite_or_null(m.phase_crossover_hz)},
          {"phase_margin_deg", finite_or_null(m.phase_margin_deg)},
          {"gain_crossover_hz", finite_or_null(m.gain_crossover_hz)},
          {"closed_loop_bandwidth_hz", finite_or_null(m.closed_loop_bandwidth_hz)},
          {"gain_margin_found", m.gain_margin_found},
          {"phase_margin_found", m.phase_margin_found}};
}

nlohmann::json fit_json(const tune::PlantFit& f) {
  nlohmann::json res = nlohmann::json::array();
  for (const tune::Resonance& r : f.resonances) {
    res.push_back({{"frequency_hz", r.frequency_hz}, {"damping", r.damping}});
  }
  return {{"inertia_kg_m2", f.inertia_kg_m2},
          {"friction_N_m_s_rad", f.friction_N_m_s_rad},
          {"delay_s", f.delay_s},
          {"resonances", res},
          {"rms_log_error", f.rms_log_error},
          {"bins_used", f.bins_used},
          {"sample_rate_hz", f.sample_rate_hz}};
}

nlohmann::json to_json(const AxisIdentification& id) {
  const tune::FrequencyResponse& g = id.response.plant;
  Complexes model;
  model.reserve(g.frequency_hz.size());
  for (double f : g.frequency_hz) {
    model.push_back(tune::evaluate_sampled(id.fit, f));
  }
  Complexes loop = id.loop;
  return {{"axis", to_string(id.axis)},
          {"samples", id.samples},
          {"duration_s", id.duration_s},
          {"lost_samples", id.lost},
          {"saturated_samples", id.saturated},
          {"segments", g.segments},
          {"sample_rate_hz", g.sample_rate_hz},
          {"frequency_hz", g.frequency_hz},
          {"plant", {{"magnitude_db", magnitude_db(g.h)}, {"phase_deg", phase_deg(g.h)}}},
          {"plant_coherence", g.coherence},
          {"input_coherence", id.response.input_coherence},
          {"sensitivity_db", magnitude_db(id.response.input_sensitivity)},
          {"complementary_sensitivity_db", magnitude_db(id.complementary_sensitivity)},
          {"loop",
           {{"frequency_hz", id.loop_frequency_hz},
            {"magnitude_db", magnitude_db(loop)},
            {"phase_deg", phase_deg(loop)}}},
          {"margins", margins_json(id.margins)},
          {"natural_frequency_hz", id.natural_frequency_hz},
          {"fit", fit_json(id.fit)},
          {"model_inertia_kg_m2", id.model_inertia_kg_m2},
          {"model", {{"magnitude_db", magnitude_db(model)}, {"phase_deg", phase_deg(model)}}}};
}

nlohmann::json identify_document(const std::string& capture,
                                 std::span<const AxisIdentification> runs) {
  nlohmann::json j;
  j["capture"] = capture;
  j["runs"] = nlohmann::json::array();
  for (const AxisIdentification& r : runs) {
    j["runs"].push_back(to_json(r));
  }
  return j;
}

}  // namespace gimbal::tunecli
