// gimbal-selftest-insn: the closed-loop self-test with instruction-count markers, for
// tools/insn-count (docs/performance.md, "Instructions per call"). It runs what the Cortex-M7
// image measures (platform/mcu/selftest/src/main_mcu.cpp) on a Linux build, the host's or a
// board's, under qemu user-mode emulation with tools/insn-count/insn_marks.c loaded: every
// call to a gimbal_insn_mark_* function below is one translated block, and the plugin counts
// the guest instructions executed between a begin mark and the end mark.
//   - the sections of a 5-s run (EstimatorStep::step, InnerLoopStep::step): every
//     call of the run, as the image's SysTick probe times them;
//   - the bare EKF (AttitudeBiasEkf::propagate, ::update) on a copy of the final filter, 200
//     calls each, as the image does;
//   - "empty" (a begin mark and the end mark with nothing between): the marks' own cost,
//     which tools/insn-count subtracts from the bare calls; "probe_empty" (the probe's begin
//     and end through the SectionProbe interface, nothing between): subtracted from the run's;
//   - "calibration" (a loop of exactly 2 instructions, 100 000 turns): must count 200 000.
// Without the plugin it runs as gimbal-selftest does, and prints the same summary.
// Usage: gimbal-selftest-insn [duration_s]
#include <cstdio>
#include <cstdlib>

#include "gimbal/platform/mcu/selftest/selftest.hpp"

// The marks: distinct, never inlined, never folded together (noipa implies noinline, noclone
// and no_icf), C names so that the plugin finds them in the symbol table.
#define GIMBAL_INSN_MARK(name) \
  extern "C" __attribute__((noipa)) void name() { asm volatile(""); }
GIMBAL_INSN_MARK(gimbal_insn_mark_begin__estimator_step)
GIMBAL_INSN_MARK(gimbal_insn_mark_begin__inner_step)
GIMBAL_INSN_MARK(gimbal_insn_mark_begin__ekf_propagate)
GIMBAL_INSN_MARK(gimbal_insn_mark_begin__ekf_update)
GIMBAL_INSN_MARK(gimbal_insn_mark_begin__empty)
GIMBAL_INSN_MARK(gimbal_insn_mark_begin__probe_empty)
GIMBAL_INSN_MARK(gimbal_insn_mark_begin__calibration)
GIMBAL_INSN_MARK(gimbal_insn_mark_end)
#undef GIMBAL_INSN_MARK

namespace {

namespace st = gimbal::selftest;

class MarkProbe final : public st::SectionProbe {
 public:
  /// While set, begin() marks "probe_empty": the probe's own cost around a section (the
  /// virtual calls into it, this test), which tools/insn-count subtracts from the run's sections.
  bool calibrating = false;

  void begin(st::Section s) override {
    if (calibrating) {
      gimbal_insn_mark_begin__probe_empty();
      return;
    }
    switch (s) {
      case st::Section::kEstimatorStep:
        gimbal_insn_mark_begin__estimator_step();
        break;
      case st::Section::kInnerStep:
        gimbal_insn_mark_begin__inner_step();
        break;
    }
  }
  void end(st::Section /*s*/) override { gimbal_insn_mark_end(); }
};

/// Exactly 2 instructions per turn on each Linux target (the count the plugin must report).
inline __attribute__((always_inline)) void two_instruction_loop(unsigned turns) {
#if defined(__x86_64__)
  asm volatile("1:\n\tdec %0\n\tjnz 1b" : "+r"(turns) : : "cc");
#elif defined(__aarch64__)
  asm volatile("1:\n\tsubs %w0, %w0, #1\n\tb.ne 1b" : "+r"(turns) : : "cc");
#elif defined(__arm__)
  asm volatile("1:\n\tsubs %0, %0, #1\n\tbne 1b" : "+r"(turns) : : "cc");
#else
#error "two_instruction_loop: no loop for this architecture"
#endif
}

}  // namespace

int main(int argc, char** argv) {
  st::SelftestConfig config;
  if (argc > 1) {
    config.duration_s = std::strtod(argv[1], nullptr);
    if (!(config.duration_s > 0.0 && config.duration_s <= 600.0)) {
      std::fputs("usage: gimbal-selftest-insn [duration_s in (0, 600]]\n", stderr);
      return 2;
    }
  }
  static st::ClosedLoopSelftest test(config);
  MarkProbe probe;
  const st::SelftestSummary s = test.run(&probe);
  st::format_summary(config, s, [](const char* t) { std::fputs(t, stdout); });

  // The bare EKF on a copy of the final filter, as the Cortex-M7 image measures it.
  static gimbal::est::AttitudeBiasEkf ekf;
  ekf = test.estimator().ekf();
  const gimbal::est::RateIncrement inc = test.last_increment();
  const gimbal::est::AttitudeMeasurement z = test.last_measurement();
  constexpr int kCalls = 200;
  for (int i = 0; i < kCalls; ++i) {
    gimbal_insn_mark_begin__ekf_propagate();
    (void)ekf.propagate(inc);
    gimbal_insn_mark_end();
  }
  for (int i = 0; i < kCalls; ++i) {
    gimbal_insn_mark_begin__ekf_update();
    (void)ekf.update(z);
    gimbal_insn_mark_end();
  }
  for (int i = 0; i < kCalls; ++i) {
    gimbal_insn_mark_begin__empty();
    gimbal_insn_mark_end();
  }
  // Through the interface, as run() calls it (a volatile pointer: no devirtualisation).
  probe.calibrating = true;
  st::SectionProbe* volatile probe_if = &probe;
  for (int i = 0; i < kCalls; ++i) {
    probe_if->begin(st::Section::kInnerStep);
    probe_if->end(st::Section::kInnerStep);
  }
  gimbal_insn_mark_begin__calibration();
  two_instruction_loop(100000);
  gimbal_insn_mark_end();
  return s.failure == nullptr ? 0 : 1;
}
