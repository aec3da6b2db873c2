// CAN codec: encode (pack + E2E CRC) and decode (CRC check + unpack) of every DBC message,
// and the full receiver path for the INS frames.
#include <benchmark/benchmark.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "gimbal/drivers/can/codec.hpp"
#include "gimbal/drivers/can/receiver.hpp"

namespace can = gimbal::drivers::can;

namespace {

template <class M>
M sample() {
  M m{};
  can::for_each_signal(m, [](const can::SignalSpec& s, auto& field) {
    using T = std::remove_cvref_t<decltype(field)>;
    if constexpr (std::is_same_v<T, bool>) {
      field = true;
    } else if constexpr (std::is_same_v<T, double>) {
      field = (s.min + 0.37 * (s.max - s.min)) * s.si_per_unit;
    } else {
      field = static_cast<T>(s.min + 0.37 * (s.max - s.min));
    }
  });
  return m;
}

template <class M>
void BM_Encode(benchmark::State& state) {
  const M m = sample<M>();
  std::uint8_t counter = 0;
  for (auto _ : state) {
    can::RawFrame f = can::encode(m, counter);
    counter = static_cast<std::uint8_t>((counter + 1U) % can::kCounterModulo);
    benchmark::DoNotOptimize(f);
  }
}

template <class M>
void BM_Decode(benchmark::State& state) {
  const can::RawFrame f = can::encode(sample<M>(), 3);
  M out{};
  for (auto _ : state) {
    benchmark::DoNotOptimize(f);
    const bool ok =
        can::check_e2e_crc(M::kId, f.data) && can::unpack(f.data, out) == can::DecodeStatus::kOk;
    benchmark::DoNotOptimize(ok);
    benchmark::DoNotOptimize(out);
  }
}

// The receiver path (dispatch, E2E, sequence, range, time) for one INS frame. The frames are
// encoded beforehand: 3840 frames 4096 us apart span 15 counter cycles and 15 time-tag wraps,
// so replaying them in a loop stays in sequence and fresh.
void BM_ReceiveInsRates1(benchmark::State& state) {
  constexpr std::size_t kFrames = 3840;
  constexpr std::uint64_t kPeriodUs = 4096;
  static std::array<can::RawFrame, kFrames> frames{};
  can::HostTransmitter tx;
  can::InsRates1 m = sample<can::InsRates1>();
  const std::uint64_t t0_us = 10'000'000;
  for (std::size_t i = 0; i < kFrames; ++i) {
    m.time_tag_us = static_cast<std::uint32_t>((t0_us + i * kPeriodUs) % can::kTimeTagModulo);
    frames[i] = tx.encode_next(m);
  }
  can::GimbalReceiver rx;
  std::uint64_t t_us = t0_us;
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(rx.receive(frames[i], t_us));
    i = i + 1 == kFrames ? 0 : i + 1;
    t_us += kPeriodUs;
  }
  if (rx.counters().rejected() != 0) {
    state.SkipWithError("receiver rejected frames");
  }
}

}  // namespace

#define GIMBAL_CAN_BENCH(M)              \
  BENCHMARK_TEMPLATE(BM_Encode, can::M); \
  BENCHMARK_TEMPLATE(BM_Decode, can::M)

GIMBAL_CAN_BENCH(InsAttitude1);
GIMBAL_CAN_BENCH(InsAttitude2);
GIMBAL_CAN_BENCH(InsRates1);
GIMBAL_CAN_BENCH(InsRates2);
GIMBAL_CAN_BENCH(CmdMode);
GIMBAL_CAN_BENCH(CmdCage);
GIMBAL_CAN_BENCH(EstDtg);
GIMBAL_CAN_BENCH(EstEncoders);
GIMBAL_CAN_BENCH(EstTime);
GIMBAL_CAN_BENCH(EstIns);
GIMBAL_CAN_BENCH(TlmAttitude);
GIMBAL_CAN_BENCH(TlmBias);
GIMBAL_CAN_BENCH(TlmBiasStd);
GIMBAL_CAN_BENCH(TlmJoints);
GIMBAL_CAN_BENCH(TlmJointRates);
GIMBAL_CAN_BENCH(TlmStatus);
GIMBAL_CAN_BENCH(TlmFaults);
GIMBAL_CAN_BENCH(TlmTiming);
GIMBAL_CAN_BENCH(TlmTimingMean);
BENCHMARK(BM_ReceiveInsRates1);

BENCHMARK_MAIN();
