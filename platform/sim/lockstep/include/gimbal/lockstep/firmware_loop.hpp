// The paper's closed loop through the firmware itself: firmware/app's
// Firmware on its Scheduler, in lock-step with a SimBoard (the plant, the byte-level devices,
// the INS on a simulated CAN wire), faster than real time and deterministic for a seed.
//
//   SimTickWaiter.wait_until(t_k) -> SimBoard.advance_to(t_k) -> the firmware's due tasks at t_k
//   -> the truth figures at t_k (the same TruthFigures as run_closed_loop)
//
// The firmware boots (BOOT: the DTG's start-up, the encoders) with the world held; the tick at
// which it first enables the amplifiers (ALIGN) is scenario t = 0; the first INS message then
// aligns the estimator and the firmware enters STABILIZE. The run fails when the firmware does
// not enable the amplifiers within kMaxBootTicks, or when the plant or the estimate diverges.
// Faults: the config's [faults] schedule and the FirmwareFaultPlan (turned into schedule
// events, after the config's) go to one FaultInjector, applied before every scenario tick;
// the CPU stalls through the board's SimCpu. Host-only.
#pragma once

#include <cstdint>
#include <expected>
#include <functional>
#include <string>
#include <vector>

#include "gimbal/closed_loop/closed_loop.hpp"
#include "gimbal/firmware/app/firmware.hpp"
#include "gimbal/firmware/recording/frame_queue.hpp"
#include "gimbal/lockstep/fault_injector.hpp"
#include "gimbal/lockstep/sim_board.hpp"
#include "gimbal/scenario/config.hpp"

namespace gimbal::sim::lockstep {

inline constexpr std::uint64_t kMaxBootTicks = 4000;

/// The firmware's config for a scenario: rates, model, controller, estimator and fusion from
/// the SimConfig, driver settings from the board, the rest at the firmware's defaults.
[[nodiscard]] fw::FirmwareConfig firmware_config_for(const sim::SimConfig& config,
                                                     const SimBoard& board);

/// Faults at scenario times (each applies before the first tick at or after its time): the
/// older way to give a few faults in code; the same as these sim::FaultSchedule events.
struct FirmwareFaultPlan {
  std::vector<double> dtg_crc_error_s;   ///< one DTG frame with a corrupted CRC each
  std::vector<double> ins_frame_drop_s;  ///< the next INS_Attitude1 frame is lost
  struct Silence {
    double from_s = 0.0;
    double to_s = 0.0;
  };
  std::vector<Silence> ins_silences;  ///< the INS sends nothing in [from, to)
};

/// The plan as schedule events: dtg_crc (count 1), can_drop of INS_Attitude1 (count 1),
/// ins_silence (duration to - from; none for an empty interval).
[[nodiscard]] sim::FaultSchedule to_schedule(const FirmwareFaultPlan& plan);

/// Called after every scenario tick (t_s, the firmware, the board): tests send commands on
/// board.host_can() and look at the firmware's state here.
using TickHook = std::function<void(double, const fw::Firmware&, SimBoard&)>;
/// As TickHook, with the fault injector (what it applied, whether something is active), after
/// the TickHook.
using FaultHook = std::function<void(double, const fw::Firmware&, SimBoard&, const FaultInjector&)>;

/// Records the firmware's CAN traffic (gimbal-sim --record): with a queue, the firmware talks
/// through a RecordingCanBus that copies every frame into it; after_tick runs after every tick,
/// outside the firmware's tasks (the caller drains the queue there; board.started() and
/// board.epoch_ns() tell the scenario's epoch once it is set).
struct CanRecording {
  fw::RecordQueue* queue = nullptr;
  std::function<void(const SimBoard&)> after_tick;
};

/// The warm start's and the temperature model's devices (fw::FirmwareDevices), a change to the
/// firmware's config, and the orderly end's bias save (as gimbal-fw's).
struct FirmwareSetup {
  hal::NvSlots* bias_store = nullptr;
  hal::WallClock* wall_clock = nullptr;
  std::function<void(fw::FirmwareConfig&)> edit;
  bool save_bias_at_end = false;
};

struct FirmwareRunOutput {
  sim::closed_loop::RunOutput run;  ///< the same figures and series as run_closed_loop
  fw::FirmwareCounters counters;
  fw::HealthCounters health;
  fw::FusionCounters fusion;
  fw::SchedulerCounters scheduler;
  drivers::can::RxCounters can_rx;
  fw::Mode final_mode = fw::Mode::kBoot;
  std::uint64_t boot_ticks = 0;  ///< ticks before scenario t = 0
  std::uint64_t ins_samples_sent = 0;
  double aligned_at_s = -1.0;    ///< scenario time of the first STABILIZE, -1 if never
  FaultCounts faults_applied{};  ///< schedule events applied, by kind
  fw::WarmStartCounters warm{};
  fw::TemperatureFit temperature_fit{};  ///< the fit the run applied (fitted at its start)
};

[[nodiscard]] std::expected<FirmwareRunOutput, std::string> run_closed_loop_through_firmware(
    const sim::SimConfig& config, const sim::closed_loop::RunOptions& options = {},
    const FirmwareFaultPlan& faults = {}, const TickHook& hook = {},
    const CanRecording& recording = {}, const FaultHook& fault_hook = {},
    const FirmwareSetup& setup = {});

}  // namespace gimbal::sim::lockstep
