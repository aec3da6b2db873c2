// Stabilization accuracy of one axis from a record (issue 15, deliverable 5: the math behind
// `gimbal-tune report`). Inputs, uniformly sampled at fs: the sight line's inertial rate on the
// axis (rad/s; the gyro, or the truth in simulation) and, optionally, the base motion's rate on
// the same axis (rad/s; the vehicle or turret rate the stabilizer rejects).
//
// Jitter. The sight-line angle is the integral of its rate, so its one-sided PSD is the rate's
// Welch PSD (welch.hpp: mean-removed, Hann-windowed segments) divided by w^2, w = 2 pi f. Bin k
// (f_k = k df, df = fs / segment, k = 1 .. segment/2) stands for [f_k - df/2, f_k + df/2) (the
// Nyquist bin for [fs/2 - df/2, fs/2]); the rate PSD is taken constant over its bin and 1/w^2
// is integrated exactly over the part of the bin inside the band:
//
//   var_band = sum_k S_rate(f_k) c_k / (4 pi^2) (1/a_k - 1/b_k),
//   [a_k, b_k) = the part of bin k inside [f_lo, f_hi)
//
// (c_k = 2 for the Nyquist bin, whose power sits in half a bin; 1 otherwise). Adjacent bands
// therefore add up exactly, and a rate PSD that is flat over each bin (white rate noise) is
// integrated without error. Nothing covers [0, df/2): the mean is removed. A band is measurable
// when at least 2 bin centres lie in [f_lo, f_hi); otherwise its RMS is NaN and it is reported
// as not measurable (never a pass). The total is the RMS over the union of the bands (the
// square root of the sum of their variances; NaN when one is not measurable). The mean rate of
// the whole record is drift, not jitter: it is reported apart (urad/s). A constant sight rate
// is no jitter (0, not a refusal).
//
// Rejection. With the base rate b and the sight rate s: H1 = S_sb / S_bb, the coherence
// g2 = |S_sb|^2 / (S_ss S_bb), and the PSD ratio |H|_psd = sqrt(S_ss / S_bb) >= |H1| (it counts
// every motion of the sight as the base's). The report uses 20 log10 |H1| where g2 >=
// min_coherence and the PSD ratio elsewhere: there the sight's own noise (the gyro's, the
// loop's) dominates and the ratio is an upper bound of |H|, so a rejection read from it is a
// lower bound (conservative: it can make a pass a fail, never the reverse), flagged as such.
// Negative dB is rejected. At a check frequency the reported dB is interpolated linearly in
// log f between the two bins around it (a bound when either is); outside [f_1, fs/2] it is not
// measurable. Magnitudes are floored at -300 dB (a sight that does not move at all); a bin
// where the base has no power at all is NaN (and a check next to it not measurable).
//
// Specification: per band a maximum jitter RMS (urad), per check frequency a minimum rejection
// X dB (20 log10 |H| <= -X). Each item gets measured, limit, and a verdict (pass, fail, not
// measurable); the overall verdict is fail when an item fails, else not measurable when one
// is, else pass.
//
// Refusals are values (never exceptions): the Welch ones (sizes differ, fewer samples than one
// segment, a bad segment or overlap, fs not finite and positive, a non-finite sample named with
// its index: "sight[12] is not finite (nan)", a base rate with no power), bad bands and specs
// (validate(), with the entry named), min_coherence outside [0, 1]. Host-only.
#pragma once

#include <complex>
#include <cstddef>
#include <expected>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "gimbal/tune/frequency_response.hpp"

namespace gimbal::tune {

/// [f_lo_hz, f_hi_hz), 0 < f_lo < f_hi <= fs/2.
struct JitterBand {
  double f_lo_hz = 0.0;
  double f_hi_hz = 0.0;
};

/// 1-10 Hz (the vehicle's and the turret's motion that the loop leaves; 1 Hz is two bins of
/// the default 4096-sample segment at 2 kHz), 10-100 Hz (the structural band: the paper's 101
/// and 258 rad/s are 16 and 41 Hz) and 100-500 Hz (up to and past the loop's 218-Hz bandwidth,
/// where the gyro's own noise is). The last needs fs >= 1 kHz (the DTG is sampled at 2 kHz).
[[nodiscard]] std::vector<JitterBand> default_jitter_bands();

/// Every band finite, 0 < f_lo < f_hi <= fs/2, in increasing order and not overlapping
/// (touching is allowed: the bands are half-open). The message names the entry: "<what>[i]: ...".
[[nodiscard]] std::expected<void, std::string> validate_bands(std::span<const JitterBand> bands,
                                                              double fs_hz,
                                                              std::string_view what = "bands");

struct AccuracyOptions {
  WelchOptions welch{};  ///< the default: 4096 samples (0.49 Hz bins at 2 kHz), half overlap
  std::vector<JitterBand> bands = default_jitter_bands();
  double min_coherence = 0.8;  ///< below it the rejection is the PSD ratio (a bound)
};

struct BandJitter {
  JitterBand band;
  double rms_urad = 0.0;  ///< NaN when not measurable
  std::size_t bins = 0;   ///< bin centres in [f_lo, f_hi)
  bool measurable = false;
};

struct JitterReport {
  double sample_rate_hz = 0.0;
  double resolution_hz = 0.0;  ///< df = fs / segment
  std::size_t segments = 0;
  double duration_s = 0.0;
  double mean_rate_urad_s = 0.0;           ///< the drift rate, not part of the jitter
  std::vector<double> frequency_hz;        ///< bins 1 .. segment/2
  std::vector<double> rate_psd;            ///< one-sided, (rad/s)^2 / Hz
  std::vector<double> angle_psd_urad2_hz;  ///< rate_psd / w^2 at the bin centre, urad^2 / Hz
  std::vector<BandJitter> bands;           ///< the options' bands
  double total_rms_urad = 0.0;             ///< over the union of the bands (NaN: see below)
  bool total_measurable = false;           ///< every band measurable
};

struct RejectionReport {
  double min_coherence = 0.0;
  std::size_t segments = 0;
  std::vector<double> frequency_hz;      ///< bins 1 .. segment/2
  std::vector<std::complex<double>> h1;  ///< S_sb / S_bb
  std::vector<double> h1_db;             ///< 20 log10 |H1|
  std::vector<double> psd_ratio_db;      ///< 10 log10 (S_ss / S_bb)
  std::vector<double> coherence;         ///< in [0, 1]
  std::vector<double> reported_db;       ///< h1_db where coherence >= min_coherence, else ratio
  std::vector<bool> from_h1;             ///< which of the two reported_db is
  std::vector<double> sight_psd;         ///< one-sided, (rad/s)^2 / Hz
  std::vector<double> base_psd;          ///< one-sided, (rad/s)^2 / Hz
};

/// The reported response at one frequency, interpolated in log f.
struct RejectionAt {
  double frequency_hz = 0.0;
  double response_db = 0.0;  ///< 20 log10 |H| (negative: rejected); NaN when not measurable
  bool upper_bound = false;  ///< a bin around it used the PSD ratio
  bool measurable = false;   ///< frequency_hz within [first bin, last bin]
};

struct AccuracyReport {
  JitterReport jitter;
  std::optional<RejectionReport> rejection;  ///< when a base rate was given
};

/// The jitter of sight_rate in `bands` (validate_bands against fs).
[[nodiscard]] std::expected<JitterReport, std::string> measure_jitter(
    std::span<const double> sight_rate, double fs_hz, std::span<const JitterBand> bands,
    const WelchOptions& o = {});

/// One band from a report's bins (the band checked as validate_bands does one).
[[nodiscard]] std::expected<BandJitter, std::string> band_jitter(const JitterReport& r,
                                                                 const JitterBand& band);

/// The rejection of base_rate in sight_rate; min_coherence in [0, 1].
[[nodiscard]] std::expected<RejectionReport, std::string> measure_rejection(
    std::span<const double> sight_rate, std::span<const double> base_rate, double fs_hz,
    const WelchOptions& o = {}, double min_coherence = 0.8);

/// Not measurable (never an error) outside the report's bins or for a frequency that is not
/// finite and positive.
[[nodiscard]] RejectionAt rejection_at(const RejectionReport& r, double frequency_hz);

/// Both: base_rate empty for none (then no rejection). Its size must otherwise be sight_rate's.
[[nodiscard]] std::expected<AccuracyReport, std::string> measure_accuracy(
    std::span<const double> sight_rate, std::span<const double> base_rate, double fs_hz,
    const AccuracyOptions& o = {});

struct JitterLimit {
  JitterBand band;
  double max_rms_urad = 0.0;
};

struct RejectionLimit {
  double frequency_hz = 0.0;
  double min_rejection_db = 0.0;  ///< > 0: 20 log10 |H| <= -min_rejection_db
};

struct AccuracySpec {
  std::vector<JitterLimit> jitter;
  std::vector<RejectionLimit> rejection;

  /// At least one item; jitter bands as validate_bands ("jitter[i]: ..."), each max_rms_urad
  /// finite and > 0; rejection frequencies finite, > 0, <= fs/2 and strictly increasing, each
  /// min_rejection_db finite and > 0 ("rejection[i]: ..."); fs finite and > 0.
  [[nodiscard]] std::expected<void, std::string> validate(double fs_hz) const;
};

enum class Verdict { pass, fail, not_measurable };

[[nodiscard]] std::string_view to_string(Verdict v);

struct JitterCheck {
  JitterBand band;
  double measured_urad = 0.0;  ///< NaN when not measurable
  double limit_urad = 0.0;
  std::size_t bins = 0;
  Verdict verdict = Verdict::not_measurable;
  bool pass = false;
  std::string note;  ///< why not measurable; empty otherwise
};

struct RejectionCheck {
  double frequency_hz = 0.0;
  double measured_db = 0.0;  ///< the rejection, -20 log10 |H| (a lower bound when upper_bound)
  double limit_db = 0.0;
  bool upper_bound = false;  ///< |H| from the PSD ratio (low coherence)
  Verdict verdict = Verdict::not_measurable;
  bool pass = false;
  std::string note;  ///< why not measurable, or that it is a bound; empty otherwise
};

struct AccuracyEvaluation {
  std::vector<JitterCheck> jitter;
  std::vector<RejectionCheck> rejection;
  Verdict overall = Verdict::not_measurable;
  bool pass = false;  ///< overall == pass
};

/// The spec against a report: refused when the spec is not valid at the report's sample rate.
/// A rejection item without a rejection report is not measurable.
[[nodiscard]] std::expected<AccuracyEvaluation, std::string> evaluate_accuracy(
    const AccuracySpec& spec, const AccuracyReport& r);

}  // namespace gimbal::tune
