// libFuzzer: the replay's capture-to-estimator path (tools/replay: load_capture,
// find_clock_offset, replay_estimator), with properties, not only crashes.
//
// Per input a capture is generated as the firmware would record it (docs/tools/replay.md): per
// 5-ms estimator step the four GMB_Est* frames with their step index, step time and increment,
// an INS sample (four INS frames, time-tagged, received `latency` after their validity time)
// every 1, 2 or 4 steps, GMB_TlmBias if asked, each frame made by the firmware's own encoder
// (drivers/can: E2E CRC, rolling counters) and written as candump log text (tools/capture's
// writer). The input steers that capture's signals (the base capture) and adds up to two
// outliers (the perturbed capture: one frame inserted or dropped each); both go through the
// text path and the replay.
//
// Input: 3 header bytes, then records.
//   header: [steps][clock][latency]: 8 + steps % 33 steps; clock bit 0 wall-clock capture
//     times (gimbal time + 1.7e9 s, as candump's), bits 1-2 an INS sample every 1, 2, 4 (or 1)
//     steps, bit 3 GMB_TlmBias every 4 steps; the INS latency = latency * 40 us.
//   record: [op][step][v (2 bytes, big-endian)], and for an insertion 10 more bytes
//     [id][flags][8 data]. op bits 0-3: 0-12 sets signal op (kSignals below) from that step on,
//     to a value by op bits 4-6: 0 the raw 16-bit v (scaled as the signal's LSB), 1 its DBC
//     minimum, 2 its maximum, 3 zero, else raw; 13 drops frame v % n of the step's n (an
//     outlier); 14-15 inserts a frame before frame v % (n + 1) of the step (an outlier): id % 19
//     of the DBC's, flags bit 0 CRC made right, bit 1 the counter its message's next, bit 2
//     (INS) time tag = line time - the tag's low 16 bits + 2048 us, bit 3 (GMB_Est*) the step's
//     index. Outliers past the second are ignored.
//
// Oracles (abort on failure). Both hold whatever numbers the estimator computes:
// - Invariants, on both captures: every state the replay reports is finite, its sigmas >= 0
//   (a fused step can never carry a NaN sigma); a capture it refuses (nothing to estimate:
//   never aligned, never fused) gets a message. Found defect 5 (EncEl = +-90 deg, inside the
//   DBC range: negative attitude variance, NaN sigmas with fused = 1).
// - Bounded damage, differential: the perturbed capture is the base plus k <= 2 outlier
//   frames, every other frame identical. One frame can cost a bounded amount, never the whole
//   replay: per outlier at most 3 fewer INS frames accepted (the frame itself, the next of its
//   identifier as a repeated counter, one more to resynchronise), 2 fewer states (the step
//   whose group it broke), 8 fewer aligned states (a re-alignment at the next INS sample, 4
//   steps at most), 12 fewer fused steps (a wrong frame at the alignment step: the firmware
//   re-aligns after 10 gated fusions in a row); a base that replays does not fail with the
//   outliers unless it had at most 12 fused steps per outlier to lose (for a refusal for want
//   of fusions: at most 12 fusions, alignments not counted). Checked only when the base
//   replays. Found defect 4 (one CRC-valid GMB_EstTime with its step time ahead: the
//   clock offset was the minimum over all of them, every INS frame stale).
// - Streaming, differential: the streaming replay of the same text (scan_capture, then
//   replay_estimator_stream: docs/tools/replay.md "Streaming") gives the in-memory replay's
//   verdict, its message, its counts and every state, bit for bit.
// docs/fuzzing.md: how long each find took, the minimized inputs (committed as regression
// seeds in corpus/regression_*, which pass since the fixes). For a person: GIMBAL_FUZZ_VERBOSE=1
// prints the outcome of both replays, GIMBAL_FUZZ_STATES=1 every state, GIMBAL_FUZZ_DUMP=<prefix>
// writes both captures
// (<prefix>.base.log, <prefix>.perturbed.log) for gimbal-replay.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <expected>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz_input.hpp"
#include "gimbal/capture/frame.hpp"
#include "gimbal/drivers/can/codec.hpp"
#include "gimbal/drivers/can/crc8.hpp"
#include "gimbal/firmware/config/firmware_config.hpp"
#include "gimbal/replay/capture_input.hpp"
#include "gimbal/replay/estimator_replay.hpp"

namespace can = gimbal::drivers::can;
namespace cap = gimbal::capture;
namespace rp = gimbal::replay;
using gimbal::fuzz::check;
using gimbal::fuzz::FuzzInput;

namespace {

constexpr std::uint64_t kStepUs = 5000;
constexpr std::uint64_t kT0Us = 1'000'000;                      // gimbal time of step 0
constexpr std::uint64_t kWallOffsetUs = 1'700'000'000'000'000;  // a candump capture's offset
constexpr std::size_t kMaxOutliers = 2;
/// Fused steps one outlier may cost: a wrong frame at the alignment step gates the fusions
/// after it until the estimator re-aligns, which the firmware does after 10 gated fusions in a
/// row (HealthConfig::divergence_consecutive), plus the sample the frame spoilt and the next.
constexpr std::size_t kFusedLoss = 12;

template <class... M>
constexpr std::array<std::uint16_t, sizeof...(M)> ids_of(can::MessageList<M...>) {
  return {M::kId...};
}
constexpr auto kIds = ids_of(can::AllMessages{});

/// The signals the input steers, SI values.
enum Signal : std::uint8_t {
  kEncBase,
  kEncAz,
  kEncEl,
  kDtgIncQ,
  kDtgIncR,
  kStepDt,
  kInsRoll,
  kInsPitch,
  kInsHeading,
  kInsP,
  kInsQ,
  kInsR,
  kInsFlags,
  kSignalCount
};
const can::SignalSpec* const kSpecs[kSignalCount] = {
    &can::EstEncoders::kSignals[1],  &can::EstEncoders::kSignals[2],
    &can::EstEncoders::kSignals[3],  &can::EstDtg::kSignals[1],
    &can::EstDtg::kSignals[2],       &can::EstTime::kSignals[2],
    &can::InsAttitude1::kSignals[1], &can::InsAttitude1::kSignals[2],
    &can::InsAttitude2::kSignals[1], &can::InsRates1::kSignals[1],
    &can::InsRates1::kSignals[2],    &can::InsRates2::kSignals[1],
    &can::InsAttitude2::kSignals[8]};

struct Values {
  std::array<double, kSignalCount> v{};
  Values() {
    v[kStepDt] = static_cast<double>(kStepUs);
    v[kInsHeading] = 1.0;
    v[kInsFlags] = 0x1F;  // attitude, heading, rates valid, time-synced, aligned
  }
};

double value_for(Signal s, std::uint8_t mode, std::uint16_t raw) {
  const can::SignalSpec& spec = *kSpecs[s];
  if (s == kInsFlags) {
    return static_cast<double>(raw & 0x3FU);
  }
  const double lsb = spec.factor * spec.si_per_unit * (spec.length > 16 ? 256.0 : 1.0);
  switch (mode) {
    case 1:
      return spec.min * spec.si_per_unit;
    case 2:
      return spec.max * spec.si_per_unit;
    case 3:
      return 0.0;
    default:
      return spec.kind == can::SignalKind::kInteger
                 ? static_cast<double>(raw)
                 : static_cast<double>(static_cast<std::int16_t>(raw)) * lsb;
  }
}

struct Edit {
  std::size_t step = 0;
  Signal signal = kEncBase;
  double value = 0.0;
};
struct Outlier {
  std::size_t step = 0;
  std::size_t position = 0;
  bool drop = false;
  std::uint8_t id = 0;
  std::uint8_t flags = 0;
  std::array<std::uint8_t, 8> data{};
};

struct Frame {
  std::uint64_t time_us = 0;  // capture time
  std::uint32_t id = 0;
  can::Payload data{};
  std::size_t step = 0;
};

struct Generated {
  std::vector<Frame> frames;
  std::vector<std::size_t> step_begin;  // index of each step's first frame
};

/// The base capture: what the firmware would record with these signal values.
Generated generate(std::size_t steps, std::uint64_t offset_us, std::size_t ins_every,
                   std::uint64_t latency_us, bool tlm_bias, const std::vector<Edit>& edits) {
  Generated g;
  can::HostTransmitter ins_tx;
  can::GimbalTransmitter gimbal_tx;
  Values val;
  auto emit = [&](std::uint64_t t_us, std::size_t k, const can::RawFrame& f) {
    g.frames.push_back(Frame{t_us + offset_us, f.id, f.data, k});
  };
  for (std::size_t k = 0; k < steps; ++k) {
    for (const Edit& e : edits) {
      if (e.step == k) {
        val.v[e.signal] = e.value;
      }
    }
    const auto& v = val.v;
    g.step_begin.push_back(g.frames.size());
    const std::uint64_t t = kT0Us + k * kStepUs;
    const auto step = static_cast<std::uint32_t>(k % 16);
    const auto flags = static_cast<unsigned>(v[kInsFlags]);
    if (k % ins_every == 0) {
      const auto tag = static_cast<std::uint32_t>((t - latency_us) & 0xFFFFFU);
      emit(t, k, ins_tx.encode_next(can::InsAttitude1{tag, v[kInsRoll], v[kInsPitch]}));
      emit(t, k,
           ins_tx.encode_next(can::InsAttitude2{.time_tag_us = tag,
                                                .heading_rad = v[kInsHeading],
                                                .attitude_valid = (flags & 1U) != 0,
                                                .heading_valid = (flags & 2U) != 0,
                                                .rates_valid = (flags & 4U) != 0,
                                                .time_synced = (flags & 8U) != 0,
                                                .aligned = (flags & 16U) != 0,
                                                .degraded = (flags & 32U) != 0}));
      emit(t, k, ins_tx.encode_next(can::InsRates1{tag, v[kInsP], v[kInsQ]}));
      emit(t, k, ins_tx.encode_next(can::InsRates2{tag, v[kInsR]}));
    }
    emit(t, k, gimbal_tx.encode_next(can::EstDtg{step, v[kDtgIncQ], v[kDtgIncR]}));
    emit(t, k, gimbal_tx.encode_next(can::EstEncoders{step, v[kEncBase], v[kEncAz], v[kEncEl]}));
    emit(t, k,
         gimbal_tx.encode_next(can::EstTime{step, static_cast<std::uint32_t>(t & 0xFFFFFFFFU),
                                            static_cast<std::uint32_t>(v[kStepDt])}));
    const bool ins_step = k % ins_every == 0;
    emit(t, k,
         gimbal_tx.encode_next(
             can::EstIns{step, static_cast<std::uint32_t>((t - latency_us) & 0xFFFFFFFFU), ins_step,
                         static_cast<double>(latency_us) * 1e-6}));
    if (tlm_bias && k % 4 == 0) {
      emit(t, k, gimbal_tx.encode_next(can::TlmBias{}));
    }
  }
  return g;
}

/// The base with the outliers: each inserted or dropped at its place, the rest unchanged.
std::vector<Frame> perturb(const Generated& base, const std::vector<Outlier>& outliers) {
  std::vector<Frame> out = base.frames;
  // Apply from the last place to the first, so that earlier indices stay valid.
  std::vector<std::pair<std::size_t, const Outlier*>> at;
  for (const Outlier& o : outliers) {
    const std::size_t b = base.step_begin[o.step];
    const std::size_t e =
        o.step + 1 < base.step_begin.size() ? base.step_begin[o.step + 1] : base.frames.size();
    at.emplace_back(b + o.position % (e - b + (o.drop ? 0 : 1)), &o);
  }
  std::stable_sort(at.begin(), at.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  for (const auto& [i, o] : at) {
    if (o->drop) {
      if (i < out.size()) {
        out.erase(out.begin() + static_cast<std::ptrdiff_t>(i));
      }
      continue;
    }
    Frame f;
    f.step = o->step;
    f.time_us = i < out.size() ? out[i].time_us : out.back().time_us;  // in time order
    f.id = kIds[o->id % kIds.size()];
    std::memcpy(f.data.data(), o->data.data(), f.data.size());
    const bool ins = f.id >= can::InsAttitude1::kId && f.id <= can::InsRates2::kId;
    if (ins && (o->flags & 4U) != 0) {
      const auto age = static_cast<std::int64_t>(can::read_bits(f.data, 12, 16)) - 2048;
      const auto tag = static_cast<std::int64_t>(f.time_us) - age;
      can::write_bits(f.data, 12, 20, static_cast<std::uint64_t>(tag) & 0xFFFFFU);
    }
    if (f.id >= can::EstDtg::kId && f.id <= can::EstIns::kId && (o->flags & 8U) != 0) {
      can::write_bits(f.data, 12, 4, o->step % 16);
    }
    if ((o->flags & 2U) != 0) {  // the counter the next frame of its identifier carries
      std::uint8_t c = 0;
      for (std::size_t j = i; j < out.size(); ++j) {
        if (out[j].id == f.id) {
          c = can::e2e_p11_counter(out[j].data);
          break;
        }
      }
      f.data[1] = static_cast<std::uint8_t>((f.data[1] & 0xF0U) | c);
    }
    if ((o->flags & 1U) != 0) {
      can::e2e_p11_protect(static_cast<std::uint16_t>(f.id), can::e2e_p11_counter(f.data), f.data);
    }
    out.insert(out.begin() + static_cast<std::ptrdiff_t>(i), f);
  }
  return out;
}

std::string capture_text(const std::vector<Frame>& frames, bool wall_clock) {
  std::string s = wall_clock ? "" : "# gimbal: source=fuzz clock=sim_us\n";
  cap::CaptureFrame c;
  c.iface = "can0";
  c.dlc = 8;
  for (const Frame& f : frames) {
    c.time_us = f.time_us;
    c.id = f.id;
    std::copy(f.data.begin(), f.data.end(), c.data.begin());
    s += cap::format_frame(c);
    s += '\n';
  }
  return s;
}

struct Outcome {
  bool ok = false;
  std::uint32_t ins_accepted = 0;
  std::size_t states = 0;
  std::size_t aligned_states = 0;
  std::size_t fused_states = 0;    ///< states with fused > 0: alignments and fusions
  std::uint64_t fusions = 0;       ///< INS attitudes fused after an alignment
  bool refused_no_fusion = false;  ///< refused as "no INS attitude was fused after the alignment"
};

bool finite_nonneg(const double (&a)[3]) {
  return std::all_of(std::begin(a), std::end(a),
                     [](double x) { return std::isfinite(x) && x >= 0.0; });
}

bool same_state(const rp::StateRecord& a, const rp::StateRecord& b) {
  auto same3 = [](const double(&x)[3], const double(&y)[3]) {
    return std::memcmp(x, y, sizeof(x)) == 0;
  };
  return std::memcmp(&a.t_s, &b.t_s, sizeof(double)) == 0 && a.step_time_us == b.step_time_us &&
         std::memcmp(&a.roll_deg, &b.roll_deg, sizeof(double)) == 0 &&
         std::memcmp(&a.pitch_deg, &b.pitch_deg, sizeof(double)) == 0 &&
         std::memcmp(&a.yaw_deg, &b.yaw_deg, sizeof(double)) == 0 &&
         same3(a.bias_deg_h, b.bias_deg_h) && same3(a.bias_sigma_deg_h, b.bias_sigma_deg_h) &&
         same3(a.attitude_sigma_deg, b.attitude_sigma_deg) &&
         std::memcmp(&a.nis, &b.nis, sizeof(double)) == 0 && a.fused == b.fused &&
         a.gated == b.gated && a.aligned == b.aligned && a.recorded_fused == b.recorded_fused;
}

/// The streaming replay of `text` against the in-memory one's result `r`.
void check_streaming(const std::string& text, const gimbal::fw::FirmwareConfig& config,
                     const std::expected<rp::EstimatorReplayResult, std::string>& r) {
  std::istringstream in1(text);
  rp::CaptureScan scan = rp::scan_capture(in1);
  std::istringstream in2(text);
  std::vector<rp::StateRecord> states;
  auto s = rp::replay_estimator_stream(
      in2, scan, config,
      {.state = [&](const rp::StateRecord& x) { states.push_back(x); }, .recorded = {}});
  check(s.has_value() == r.has_value(), "the streaming replay gives the same verdict");
  if (!r) {
    check(s.error() == r.error(), "the streaming replay refuses with the same message");
    return;
  }
  check(s->steps == r->steps && s->fused == r->fused && s->gated == r->gated &&
            s->aligns == r->aligns && s->input.ins_rx.accepted == r->input.ins_rx.accepted &&
            s->input.clock_outliers == r->input.clock_outliers && s->problems == r->problems,
        "the streaming replay gives the same counts");
  check(states.size() == r->states.size() &&
            std::equal(states.begin(), states.end(), r->states.begin(), same_state),
        "the streaming replay gives every state bit for bit");
}

Outcome replay(const std::string& text, const gimbal::fw::FirmwareConfig& config) {
  std::istringstream in(text);
  rp::LoadedCapture c = rp::load_capture(in);
  rp::find_clock_offset(c);
  auto r = rp::replay_estimator(c, config);
  check_streaming(text, config, r);
  Outcome o;
  if (!r) {
    if (std::getenv("GIMBAL_FUZZ_VERBOSE") != nullptr) {
      std::fprintf(stderr, "replay_estimator_fuzz: refused: %s\n", r.error().c_str());
    }
    check(!r.error().empty(), "a capture the replay refuses gets a message");
    o.refused_no_fusion = r.error().starts_with("no INS attitude was fused after the alignment");
    return o;
  }
  o.ok = true;
  o.ins_accepted = r->input.ins_rx.accepted;
  o.states = r->states.size();
  o.fusions = r->fused;
  const bool print = std::getenv("GIMBAL_FUZZ_STATES") != nullptr;
  for (const rp::StateRecord& s : r->states) {
    if (print) {  // every state, for a person reading a finding
      std::fprintf(stderr,
                   "t %.3f aligned %d fused %u gated %u att_sigma %g %g %g bias_sigma %g %g %g\n",
                   s.t_s, s.aligned ? 1 : 0, s.fused, s.gated, s.attitude_sigma_deg[0],
                   s.attitude_sigma_deg[1], s.attitude_sigma_deg[2], s.bias_sigma_deg_h[0],
                   s.bias_sigma_deg_h[1], s.bias_sigma_deg_h[2]);
    }
    check(std::isfinite(s.t_s) && std::isfinite(s.roll_deg) && std::isfinite(s.pitch_deg) &&
              std::isfinite(s.yaw_deg) && std::isfinite(s.nis) && s.nis >= 0.0,
          "every reported state is finite");
    check(std::all_of(std::begin(s.bias_deg_h), std::end(s.bias_deg_h),
                      [](double x) { return std::isfinite(x); }),
          "every reported bias is finite");
    check(finite_nonneg(s.bias_sigma_deg_h) && finite_nonneg(s.attitude_sigma_deg),
          s.fused > 0 ? "a fused step carries finite sigmas >= 0"
                      : "every reported sigma is finite and >= 0");
    o.aligned_states += s.aligned ? 1U : 0U;
    o.fused_states += s.fused > 0 ? 1U : 0U;
  }
  return o;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzInput in(data, size);
  const std::size_t steps = 8 + in.u8() % 33;
  const std::uint8_t clock = in.u8();
  const bool wall_clock = (clock & 1U) != 0;
  constexpr std::size_t kInsEvery[4] = {1, 2, 4, 1};
  const std::size_t ins_every = kInsEvery[(clock >> 1U) & 3U];
  const bool tlm_bias = (clock & 8U) != 0;
  const std::uint64_t latency_us = in.u8() * 40ULL;

  std::vector<Edit> edits;
  std::vector<Outlier> outliers;
  while (in.remaining() >= 4) {
    const std::uint8_t op = in.u8();
    const std::size_t step = in.u8() % steps;
    const std::uint16_t v = in.u16();
    const unsigned kind = op & 0x0FU;
    if (kind < kSignalCount) {
      const auto s = static_cast<Signal>(kind);
      edits.push_back(Edit{step, s, value_for(s, static_cast<std::uint8_t>((op >> 4U) & 7U), v)});
      continue;
    }
    Outlier o;
    o.step = step;
    o.position = v & 0xFFU;
    o.drop = kind == 13;
    if (!o.drop) {
      o.id = in.u8();
      o.flags = in.u8();
      o.data = in.bytes<8>();
    }
    if (outliers.size() < kMaxOutliers) {
      outliers.push_back(o);
    }
  }

  gimbal::fw::FirmwareConfig config;
  gimbal::fw::apply_derived(config);
  const std::uint64_t offset = wall_clock ? kWallOffsetUs : 0;
  const Generated base = generate(steps, offset, ins_every, latency_us, tlm_bias, edits);
  // GIMBAL_FUZZ_DUMP=prefix: both captures as files, for gimbal-replay (a finding's input).
  const char* dump = std::getenv("GIMBAL_FUZZ_DUMP");
  const std::string base_text = capture_text(base.frames, wall_clock);
  if (dump != nullptr) {
    std::ofstream(std::string(dump) + ".base.log") << base_text;
  }
  // A base the replay refuses (nothing it could estimate: never aligned, never fused) has
  // nothing an outlier could take away.
  const Outcome b = replay(base_text, config);
  Outcome p = b;
  const std::size_t k = outliers.size();
  if (k > 0 && b.ok) {
    const std::string text = capture_text(perturb(base, outliers), wall_clock);
    if (dump != nullptr) {
      std::ofstream(std::string(dump) + ".perturbed.log") << text;
    }
    p = replay(text, config);
    if (!p.ok) {
      // A refusal for want of fusions is owed when the base had no more fusions (alignments
      // excluded: a base that re-aligns every step at +-90 deg may have one) than k outliers may
      // cost; any other refusal when it had no more fused steps than that.
      const std::uint64_t had = p.refused_no_fusion ? b.fusions : b.fused_states;
      check(had <= kFusedLoss * k, "an outlier frame does not make a good replay fail");
    } else {
      check(p.fused_states + kFusedLoss * k >= b.fused_states,
            "one outlier frame costs at most 12 fused steps");
      check(p.ins_accepted + 3 * k >= b.ins_accepted,
            "one outlier frame costs at most 3 accepted INS frames");
      check(p.states + 2 * k >= b.states, "one outlier frame costs at most 2 states");
      check(p.aligned_states + 8 * k >= b.aligned_states,
            "one outlier frame costs at most 8 aligned states");
    }
  }
  if (std::getenv("GIMBAL_FUZZ_VERBOSE") != nullptr) {  // what an input reached, for a person
    std::fprintf(stderr,
                 "replay_estimator_fuzz: %zu steps; base: %u INS accepted, %zu states (%zu "
                 "aligned, %zu fused); with %zu outliers: %u, %zu (%zu, %zu)\n",
                 steps, b.ins_accepted, b.states, b.aligned_states, b.fused_states, k,
                 p.ins_accepted, p.states, p.aligned_states, p.fused_states);
  }
  return 0;
}
