// gimbal-selftest.elf: the closed-loop self-test on the Cortex-M7 (QEMU mps2-an500). Builds
// the scenario (the only heap use), locks the heap, runs, prints the same summary as the host
// build through semihosting, then the image's own figures ("mcu." lines: per-call SysTick
// times, which are instruction counts under qemu -icount shift=0, and stack depths by
// painting), checks that the heap now refuses, and exits with the result as qemu's status.
#include <array>
#include <cstdint>
#include <cstdlib>

#include "gimbal/estimator/ekf.hpp"
#include "gimbal/platform/mcu/board.hpp"
#include "gimbal/platform/mcu/selftest/selftest.hpp"
#include "gimbal/platform/mcu/semihosting.hpp"
#include "gimbal/platform/mcu/systick_clock.hpp"

namespace {

namespace mcu = gimbal::platform::mcu;
namespace st = gimbal::selftest;

constexpr std::uint32_t kCoreClockHz = 25'000'000;  // mps2-an500 SYSCLK
constexpr std::uint64_t kStackSamples = 64;         // calls of each section probed for stack
constexpr std::size_t kSections = 3;

struct SectionStats {
  std::uint64_t calls = 0;
  std::uint64_t ticks = 0;
  std::uint64_t max_ticks = 0;
  std::size_t stack_bytes = 0;
};

class McuProbe final : public st::SectionProbe {
 public:
  explicit McuProbe(mcu::SysTickClock& clock) : clock_(clock) {}
  void begin(st::Section s) override {
    SectionStats& st = stats_[static_cast<std::size_t>(s)];
    probing_ = st.calls < kStackSamples;
    if (probing_) {
      stack_.arm();
    }
    t0_ = clock_.ticks();
  }
  void end(st::Section s) override {
    const std::uint64_t dt = clock_.ticks() - t0_;
    SectionStats& st = stats_[static_cast<std::size_t>(s)];
    ++st.calls;
    st.ticks += dt;
    st.max_ticks = dt > st.max_ticks ? dt : st.max_ticks;
    if (probing_) {
      const std::size_t used = stack_.used_bytes();
      st.stack_bytes = used > st.stack_bytes ? used : st.stack_bytes;
    }
  }
  void reset() { stats_ = {}; }
  [[nodiscard]] const SectionStats& stats(st::Section s) const {
    return stats_[static_cast<std::size_t>(s)];
  }

 private:
  mcu::SysTickClock& clock_;
  std::array<SectionStats, kSections> stats_{};
  mcu::StackProbe stack_;
  std::uint64_t t0_ = 0;
  bool probing_ = false;
};

void put(const char* key, std::uint64_t v) {
  char buf[24];
  mcu::write0("mcu.");
  mcu::write0(key);
  mcu::write0(" = ");
  mcu::write0(st::format_u64(v, buf));
  mcu::write0("\n");
}

void put_d(const char* key, double v) {
  char buf[40];
  mcu::write0("mcu.");
  mcu::write0(key);
  mcu::write0(" = ");
  mcu::write0(st::format_double(v, buf, 6));
  mcu::write0("\n");
}

/// SysTick ticks to guest instructions under -icount shift=0 (1 ns of virtual time each).
double ticks_to_insn(double ticks) { return ticks * (1e9 / kCoreClockHz); }

void put_section(const char* name, const SectionStats& s, double overhead_ticks) {
  mcu::write0("mcu.section ");
  mcu::write0(name);
  mcu::write0("\n");
  put("  calls", s.calls);
  const double mean = s.calls > 0 ? static_cast<double>(s.ticks) / static_cast<double>(s.calls) : 0;
  put_d("  insn_per_call_mean", ticks_to_insn(mean - overhead_ticks));
  put_d("  insn_per_call_max", ticks_to_insn(static_cast<double>(s.max_ticks) - overhead_ticks));
  put("  stack_bytes_max", s.stack_bytes);
}

/// Mean SysTick ticks of n calls of f (minus nothing: the caller subtracts the overhead).
template <class F>
double mean_ticks(mcu::SysTickClock& clock, int n, F&& f) {
  const std::uint64_t t0 = clock.ticks();
  for (int i = 0; i < n; ++i) {
    f();
  }
  return static_cast<double>(clock.ticks() - t0) / n;
}

}  // namespace

extern "C" int gimbal_mcu_main() {
  static mcu::SysTickClock clock(kCoreClockHz);
  clock.start();

  // Start-up: the scenario's tables are the only allocation; then no heap.
  static const st::SelftestConfig config{};
  static st::ClosedLoopSelftest test(config);
  mcu::lock_heap();

  static McuProbe probe(clock);
  // The probe's own cost inside its window (about one SysTick read), subtracted from each call.
  const double overhead =
      mean_ticks(clock, 256, [] { (void)clock.ticks(); }) - mean_ticks(clock, 256, [] {});
  // Calibration of the tick-to-instruction scale: a loop of exactly 2 instructions per turn
  // (subs, bne), 100000 turns: 200000 instructions under -icount shift=0.
  const std::uint64_t c0 = clock.ticks();
  std::uint32_t turns = 100000;
  asm volatile(
      "1:\n\t"
      "subs %0, %0, #1\n\t"
      "bne 1b"
      : "+r"(turns)
      :
      : "cc");
  const std::uint64_t calib_ticks = clock.ticks() - c0;

  const std::uint64_t t_run0 = clock.ticks();
  const st::SelftestSummary s = test.run(&probe);
  const std::uint64_t run_ticks = clock.ticks() - t_run0;
  st::format_summary(config, s, mcu::write0);

  // The bare EKF on a copy of the final filter: propagate and update per call.
  static gimbal::est::AttitudeBiasEkf ekf;
  ekf = test.estimator().ekf();
  const gimbal::est::RateIncrement inc = test.last_increment();
  const gimbal::est::AttitudeMeasurement z = test.last_measurement();
  constexpr int kN = 200;
  const double loop = mean_ticks(clock, kN, [] {});
  const double t_prop = mean_ticks(clock, kN, [&] { (void)ekf.propagate(inc); }) - loop;
  const double t_upd = mean_ticks(clock, kN, [&] { (void)ekf.update(z); }) - loop;
  mcu::StackProbe sp;
  sp.arm();
  (void)ekf.propagate(inc);
  const std::size_t stack_prop = sp.used_bytes();
  sp.arm();
  (void)ekf.update(z);
  const std::size_t stack_upd = sp.used_bytes();

  mcu::write0("mcu: Cortex-M7 figures (instruction counts valid under qemu -icount shift=0)\n");
  put("core_clock_hz", kCoreClockHz);
  put_d("calibration_insn_for_200000", ticks_to_insn(static_cast<double>(calib_ticks)));
  put_d("run_insn", ticks_to_insn(static_cast<double>(run_ticks)));
  put_section("estimator_step (EstimatorStep::step: EKF propagate + history, INS fusions)",
              probe.stats(st::Section::kEstimatorStep), overhead);
  put_section(
      "inner_step (InnerLoopStep::step: eq. 4, bias correction, joint rates, guidance, "
      "Stabilizer::step)",
      probe.stats(st::Section::kInnerStep), overhead);
  put_d("ekf_propagate_insn_per_call", ticks_to_insn(t_prop));
  put("ekf_propagate_stack_bytes", stack_prop);
  put_d("ekf_update_insn_per_call", ticks_to_insn(t_upd));
  put("ekf_update_stack_bytes", stack_upd);
  put("stack_size_bytes", mcu::stack_size_bytes());
  put("stack_high_water_bytes", mcu::stack_high_water_bytes());
  put("heap_used_at_startup_bytes", mcu::heap_used_bytes());
  put("heap_refusals_during_run", mcu::heap_refusals());

  // The hal clock and tick waiter of the board: a 100 us wait ends at or after its deadline.
  static mcu::SysTickWaiter waiter(clock);
  const std::uint64_t deadline_ns = clock.now_ns() + 100'000;
  const auto woke = waiter.wait_until(deadline_ns);
  const bool waiter_ok = woke.has_value() && *woke >= deadline_ns && clock.now_ns() >= *woke;
  put("tick_waiter_ok", waiter_ok ? 1U : 0U);

  // No heap after start-up: a request now must be refused.
  const std::uint32_t refusals_before = mcu::heap_refusals();
  void* volatile p = std::malloc(64);
  const bool heap_refused = p == nullptr && mcu::heap_refusals() > refusals_before;
  put("heap_refused_after_startup", heap_refused ? 1U : 0U);
  if (!heap_refused) {
    mcu::write0("mcu: FAIL (malloc succeeded after start-up)\n");
    return 1;
  }
  if (!waiter_ok) {
    mcu::write0("mcu: FAIL (the SysTick waiter woke before its deadline)\n");
    return 1;
  }
  return s.failure == nullptr ? 0 : 1;
}
