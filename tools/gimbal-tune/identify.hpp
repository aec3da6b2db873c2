// `gimbal-tune identify`: one tuning run's plant and loop (docs/tuning.md).
//
// From the run's excitation r, torque command u and gyro rate y at the inner rate fs:
//   - the plant G = S_yr / S_ur and the loop's input sensitivity S = S_ur / S_rr, Welch-
//     averaged (gimbal::tune::estimate_from_excitation), with their coherences;
//   - the measured loop L = 1 / S - 1 and its complementary sensitivity T = 1 - S, on the bins
//     where the plant's coherence reaches min_coherence and the input's min_input_coherence
//     (lower: the sensor noise the loop feeds back makes u noisy, which the averaged S_ur does
//     not bias but the coherence shows), and the margins of that measured L
//     (gimbal::tune::loop_margins): what the loop running during the run had;
//   - the parametric fit of G (gimbal::tune::fit_plant): inertia, friction, delay, resonances,
//     on the bins where |S| >= min_sensitivity_db.
//
// Refused with a message (never a crash): a run with more than max_lost_fraction of its
// samples lost; an excitation that saturates the torque (more than max_saturated_fraction of
// the samples at the amplifier's limit, where the plant input is not what the loop asked); too
// little coherence (the fit's own refusal, or no coherent bin for the margins).
#pragma once

#include <complex>
#include <cstddef>
#include <expected>
#include <string>
#include <vector>

#include "gimbal/tune/frequency_response.hpp"
#include "gimbal/tune/margins.hpp"
#include "gimbal/tune/plant_fit.hpp"
#include "tune_capture.hpp"

namespace gimbal::tunecli {

struct IdentifyOptions {
  double sample_rate_hz = 2000.0;    ///< the firmware's inner rate
  std::size_t segment = 4096;        ///< Welch segment, samples (a power of two)
  double min_coherence = 0.8;        ///< of y against r: the plant's bins, the fit's
  double min_input_coherence = 0.5;  ///< of u against r as well: the measured loop's bins
  /// Bins where the loop rejects the excitation by more than this (|S| below it) are left out
  /// of the fit: there the rate the plant gives is buried under the sensor noise, while the
  /// coherence against r can still look high.
  double min_sensitivity_db = -30.0;
  double f_min_hz = 1.0;  ///< the fit's band; f_max 0: 0.45 fs
  double f_max_hz = 0.0;
  double torque_limit_N_m = 15.0;  ///< the axis's amplifier limit ([controller] tau_max_*)
  double max_lost_fraction = 0.01;
  double max_saturated_fraction = 0.001;
};

inline constexpr std::size_t kNaturalFrequencyHold = 3;

struct AxisIdentification {
  TuneAxisName axis = TuneAxisName::kElevation;
  std::size_t samples = 0;
  double duration_s = 0.0;
  std::uint64_t lost = 0;
  std::uint64_t saturated = 0;  ///< samples at the torque limit
  tune::ExcitationResponse response;
  std::vector<std::complex<double>> complementary_sensitivity;  ///< T = 1 - S, every bin
  std::vector<double> loop_frequency_hz;                        ///< the coherent bins
  std::vector<std::complex<double>> loop;                       ///< measured L there
  tune::LoopMargins margins{};                                  ///< of the measured L
  /// The measured closed loop's natural frequency: the lowest coherent bin where arg S falls
  /// through +90 deg (Re(1 + L) = Re(1 / S) from < 0 to >= 0 with Im L < 0) and stays past it
  /// over the next kNaturalFrequencyHold bins (a noisy bin does not make a crossing); 0: none.
  /// The definition of tune::LoopResponse::natural_frequency_hz, on the measurement.
  double natural_frequency_hz = 0.0;
  tune::PlantFit fit;
  /// The axis's inertia in the config's [plant] (M0 at the paper's point, what the dynamic
  /// inversion uses), kg m^2; 0: not known (the caller fills it in, identify_run does not).
  double model_inertia_kg_m2 = 0.0;
};

[[nodiscard]] std::expected<AxisIdentification, std::string> identify_run(const TuneSeries& run,
                                                                          const IdentifyOptions& o);

}  // namespace gimbal::tunecli
