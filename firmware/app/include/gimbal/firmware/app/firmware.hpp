// The firmware application: the drivers and the steps of the portable core wired into four
// fixed-rate tasks on one scheduler (docs/firmware/app.md, docs/architecture.md).
//
//   inner     (2 kHz)  CAN drain (bounded) -> commands, the INS input; DTG read; encoders;
//                      the inner-loop step (eq. 4, the increment, bias correction, guidance,
//                      PI with dynamic inversion); torque out; fast health; mode step
//   estimator (200 Hz) the estimator step (align / propagate the increment / fuse each INS
//                      attitude at its validity time); the estimator-input frames (GMB_Est*)
//   telemetry (50 Hz)  the telemetry publisher's GMB_Tlm* frames
//   health    (10 Hz)  INS silence and validity, CAN errors and bus-off, overruns; reactions
//                      (SAFE, coast, realign, bus recovery)
// In one tick the tasks run in that order, so the estimator sees the increment through this
// tick's DTG sample, and telemetry the estimate of this tick.
//
// The steps (InsInput, InnerLoopStep, EstimatorStep, TelemetryPublisher) are the same ones
// the model-level closed loop, the Cortex-M7 self-test and the replay call; Firmware reads the
// drivers, wires the steps and applies the mode machine's outputs.
//
// Portable: every device comes in through a hal interface, time from the injected clock, no
// heap (drivers are built in place at start()), no exceptions.
#pragma once

#include <array>
#include <cstdint>
#include <expected>
#include <optional>

#include "gimbal/control/joint_rate_filter.hpp"
#include "gimbal/drivers/can/ins_sample.hpp"
#include "gimbal/drivers/can/receiver.hpp"
#include "gimbal/drivers/dtg/dtg_driver.hpp"
#include "gimbal/drivers/encoder/encoder_driver.hpp"
#include "gimbal/firmware/app/param_link.hpp"
#include "gimbal/firmware/app/param_service.hpp"
#include "gimbal/firmware/app/stall_error.hpp"
#include "gimbal/firmware/config/firmware_config.hpp"
#include "gimbal/firmware/estimation/bias_record.hpp"
#include "gimbal/firmware/estimation/estimator_step.hpp"
#include "gimbal/firmware/estimation/fusion_estimator.hpp"
#include "gimbal/firmware/guidance/guidance.hpp"
#include "gimbal/firmware/health/health_monitor.hpp"
#include "gimbal/firmware/inner_loop/inner_loop_step.hpp"
#include "gimbal/firmware/ins/ins_input.hpp"
#include "gimbal/firmware/modes/mode_machine.hpp"
#include "gimbal/firmware/scheduler/scheduler.hpp"
#include "gimbal/firmware/store/pending_write.hpp"
#include "gimbal/firmware/telemetry/telemetry_publisher.hpp"
#include "gimbal/firmware/tune/tuning_run.hpp"
#include "gimbal/hal/can_bus.hpp"
#include "gimbal/hal/clock.hpp"
#include "gimbal/hal/gpio_edges.hpp"
#include "gimbal/hal/nv_slots.hpp"
#include "gimbal/hal/result.hpp"
#include "gimbal/hal/spi_device.hpp"
#include "gimbal/hal/torque_output.hpp"
#include "gimbal/hal/wall_clock.hpp"

namespace gimbal::fw {

struct FirmwareDevices {
  hal::SpiDevice& dtg_spi;
  hal::GpioEdgeSource& encoder_edges;
  hal::CanBus& can;
  hal::TorqueOutput& torque;
  hal::MonotonicClock& clock;
  /// The parameter store (docs/firmware/store.md, parameters.md "Saved"); nullptr: the
  /// config given to start() only.
  hal::NvSlots* store = nullptr;
  /// The bias store (docs/firmware/store.md, "The bias store"): the converged bias estimate
  /// for the next power-on's warm start; nullptr: every start is cold.
  hal::NvSlots* bias_store = nullptr;
  /// The time of day across power cycles, for the warm start's elapsed time; nullptr: no warm
  /// start and no bias save (an elapsed time nobody knows is not trusted).
  hal::WallClock* wall_clock = nullptr;
  /// The platform calls Firmware::service_store() from its own context (a writer thread, an
  /// idle loop), so no task waits for a medium write; false: the health task writes itself.
  bool store_writer = false;
};

/// What start() found in the parameter store.
enum class StoreStatus : std::uint8_t {
  kNoStore,     ///< no store device
  kEmpty,       ///< nothing saved: the config given to start()
  kLoaded,      ///< the saved set applied over it
  kCorrupt,     ///< no whole record, though a slot holds bytes: the config given (health flag)
  kRefused,     ///< a whole record this firmware refuses: the config given (store_key() names
                ///< the key, or "" for a malformed set)
  kUnreadable,  ///< the medium failed, or its slots are larger than the firmware's buffer
};

[[nodiscard]] const char* to_string(StoreStatus s);

enum class SaveError : std::uint8_t {
  kNoStore,       ///< no store device
  kTooLarge,      ///< the changed keys do not fit a slot
  kMedium,        ///< the medium refused the write (the old record stays)
  kNotConverged,  ///< a bias save: not aligned, or a bias sigma above the policy's
  kNoTime,        ///< a bias save: no wall clock, or it is not set, or no DTG temperature yet
};
[[nodiscard]] const char* to_string(SaveError e);

/// The bias warm start of this run (docs/firmware/app.md, "Warm start").
struct WarmStartCounters {
  bool prior_used = false;     ///< the first alignment started from the saved bias
  std::uint8_t warm_axes = 0;  ///< how many of its axes the prior trusted (0..3)
  bool no_time = false;        ///< a saved bias, but no wall-clock time to age it: cold
  bool missed = false;         ///< a saved bias, but the filter aligned before a DTG sample
  std::uint64_t saves = 0;     ///< bias records written
  std::uint64_t save_failures = 0;
  std::uint32_t last_sequence = 0;  ///< of the last bias record written
  // The DTG temperature model (docs/estimator.md, "Temperature").
  bool model_active = false;             ///< the feed-forward of this run (fitted at start())
  std::uint64_t model_observations = 0;  ///< added this run
};

enum class StartError : std::uint8_t {
  kBadConfig,     ///< validate() refused it (see problem())
  kEncoderInit,   ///< the encoder driver refused its config or could not read the lines
  kStabilizer,    ///< the controller refused its config or the model
  kEstimator,     ///< the EKF or the fusion refused its config
  kGuidance,      ///< guidance refused its config
  kHealth,        ///< the health monitor refused its config
  kScheduler,     ///< the scheduler refused the rates
  kTorqueLimits,  ///< the amplifiers refused the limits
  kCanFilters,    ///< the CAN bus refused the receive filters
};
[[nodiscard]] const char* to_string(StartError e);

/// What the inner loop read and commanded on its last tick.
struct InnerState {
  est::JointAngles encoders{};  ///< unwrapped, continuous angles
  bool encoders_valid = false;
  /// Every count known exactly (no fault since the reference): the angles are the truth within
  /// the encoders' resolution. The estimator aligns only on referenced encoders.
  bool encoders_referenced = false;
  double encoder_uncertainty_rad = 0.0;  ///< the largest; +inf when a count is lost
  ctl::JointRateEstimate joint_rates{};
  double psi_t_rate_rad_s = 0.0;
  est::Vec3 raw_w_m_0_m_rad_s = est::Vec3::Zero();   ///< [p_m eq. 4, q_m, r_m] before correction
  est::Vec3 loop_w_m_0_m_rad_s = est::Vec3::Zero();  ///< what the PI used
  RateSetpoint setpoint{};
  hal::TorqueCommand torque{};  ///< applied (after the amplifier's limits)
  bool saturated_a = false;
  bool saturated_e = false;
  bool dtg_valid = false;
  std::uint32_t dtg_consecutive_invalid = 0;
  std::uint32_t encoder_consecutive_invalid = 0;
};

struct FirmwareCounters {
  std::uint64_t inner_runs = 0;
  std::uint64_t estimator_runs = 0;
  std::uint64_t telemetry_runs = 0;
  std::uint64_t health_runs = 0;
  std::uint64_t can_frames_read = 0;
  std::uint64_t can_budget_exhausted = 0;  ///< ticks that read their whole budget
  std::uint64_t ins_samples = 0;           ///< complete INS samples assembled
  std::uint64_t ins_unusable = 0;          ///< samples whose validity bits forbid fusion
  std::uint64_t ins_queue_overflows = 0;   ///< samples dropped before the estimator saw them
  std::uint64_t commands_accepted = 0;
  std::uint64_t commands_rejected = 0;  ///< by the mode machine or at the CAN checks
  std::uint64_t aligns = 0;
  std::uint64_t bias_resets = 0;
  std::uint64_t driver_restarts = 0;
  std::uint64_t can_recoveries = 0;
  std::uint64_t tx_frames = 0;
  std::uint64_t tx_failures = 0;  ///< frames the bus refused (queue full, bus-off)
  std::uint64_t torque_failures = 0;
  std::uint64_t dtg_held_ticks = 0;      ///< DTG reads without a valid sample (rate held)
  std::uint64_t encoder_held_ticks = 0;  ///< encoder reads not valid (angles held)
  std::uint64_t stabilizer_bad_input = 0;
  std::uint64_t tune_runs = 0;    ///< tuning runs started
  std::uint64_t tune_aborts = 0;  ///< ended by a hard limit (TuningRun::last_abort() says which)
  std::uint64_t param_apply_failures = 0;  ///< a checked parameter change a part refused
};

class Firmware {
 public:
  explicit Firmware(const FirmwareDevices& devices);
  Firmware(const Firmware&) = delete;
  Firmware& operator=(const Firmware&) = delete;

  /// Builds the drivers, configures every part and registers the tasks; the scheduler's
  /// grid starts at the clock's now + one period. min_period_ns: the platform waiter's.
  [[nodiscard]] gimbal::Result<void, StartError> start(const FirmwareConfig& config,
                                                       std::uint64_t min_period_ns);
  [[nodiscard]] const ConfigProblem& problem() const { return problem_; }

  [[nodiscard]] Scheduler& scheduler() { return scheduler_; }
  [[nodiscard]] const Scheduler& scheduler() const { return scheduler_; }

  // The tasks (the scheduler calls them; public for tests).
  void inner_task(const TickInfo& tick);
  void estimator_task(const TickInfo& tick);
  void telemetry_task(const TickInfo& tick);
  void health_task(const TickInfo& tick);

  [[nodiscard]] Mode mode() const { return modes_.mode(); }
  [[nodiscard]] const ModeMachine& modes() const { return modes_; }
  [[nodiscard]] const HealthMonitor& health() const { return health_; }
  [[nodiscard]] const FusionEstimator& estimator() const { return estimator_.fusion(); }
  [[nodiscard]] const Guidance& guidance() const { return loop_.guidance(); }
  [[nodiscard]] const TuningRun& tuning() const { return tune_; }
  [[nodiscard]] const InnerState& inner() const { return inner_; }
  [[nodiscard]] const FirmwareCounters& counters() const { return counters_; }
  [[nodiscard]] const drivers::can::GimbalReceiver& receiver() const { return receiver_; }
  [[nodiscard]] const drivers::dtg::DtgDriver* dtg() const { return dtg_ ? &*dtg_ : nullptr; }
  [[nodiscard]] const drivers::encoder::EncoderDriver* encoders() const {
    return encoders_ ? &*encoders_ : nullptr;
  }
  [[nodiscard]] drivers::can::CmdResult last_command_result() const { return last_cmd_result_; }
  [[nodiscard]] const FirmwareConfig& config() const { return config_; }
  [[nodiscard]] double last_nis() const { return last_nis_; }
  /// The last complete INS sample (valid once counters().ins_samples > 0).
  [[nodiscard]] const drivers::can::InsSample& latest_ins() const { return ins_.latest(); }
  [[nodiscard]] bool aligned() const { return estimator_.aligned(); }

  /// The parameter service (param_service.hpp): sets are checked in the current mode and
  /// applied at the start of the next inner tick.
  [[nodiscard]] const ParamService& params() const { return params_; }
  [[nodiscard]] const ParamLink& param_link() const { return param_link_; }
  [[nodiscard]] gimbal::Result<void, params::ParamError> set_param(std::uint16_t id, double value,
                                                                   bool commit) {
    return params_.set(id, value, mode(), commit);
  }
  [[nodiscard]] gimbal::Result<void, params::ParamError> revert_params() {
    return params_.revert(mode());
  }
  /// Saves the running parameters that differ from start()'s config into the store; its
  /// sequence number. A medium write can take milliseconds (an fsync, a flash erase): call it
  /// from the platform's own context, not from a task.
  [[nodiscard]] gimbal::Result<std::uint32_t, SaveError> save_params();
  [[nodiscard]] StoreStatus store_status() const { return store_status_; }
  /// Saves the converged bias estimate into the bias store now (an orderly end); the same
  /// rule as the periodic save (FirmwareConfig::warm_start). Not from a task.
  [[nodiscard]] gimbal::Result<std::uint32_t, SaveError> save_bias();
  /// What start() found in the bias store.
  [[nodiscard]] StoreStatus bias_store_status() const { return bias_store_status_; }
  [[nodiscard]] const WarmStartCounters& warm_start() const { return warm_; }
  /// The DTG temperature model: the bins it has learnt and the fit this run applies.
  [[nodiscard]] const TemperatureModel& temperature_model() const { return temp_model_; }
  /// What the temperature model took out of the last DTG sample [y, z] (0 while inactive):
  /// the EKF's bias is the DTG's minus this.
  [[nodiscard]] const Eigen::Vector2d& dtg_feed_forward_rad_s() const {
    return dtg_feed_forward_rad_s_;
  }
  /// The platform's writer (FirmwareDevices::store_writer): writes the saves the tasks asked
  /// for (a Save on CAN, the periodic bias save); returns at once when none waits. One
  /// writer context; it may run beside the tasks.
  void service_store();
  /// The key a refused record named (StoreStatus::kRefused), or "".
  [[nodiscard]] std::string_view store_key() const { return store_key_.data(); }
  /// The keys the saved set changed (StoreStatus::kLoaded).
  [[nodiscard]] std::uint16_t store_keys_loaded() const { return store_keys_loaded_; }

  /// The largest store slot the firmware reads (its two buffers' size; FlashSlots: 4 092 B);
  /// a device with larger slots is kUnreadable.
  static constexpr std::size_t kStoreSlotBytes = 4096;

  /// Task indices in the scheduler (registration order).
  static constexpr std::size_t kInnerTask = 0;
  static constexpr std::size_t kEstimatorTask = 1;
  static constexpr std::size_t kTelemetryTask = 2;
  static constexpr std::size_t kHealthTask = 3;

 private:
  template <void (Firmware::*Method)(const TickInfo&)>
  class MemberTask final : public Task {
   public:
    explicit MemberTask(Firmware& fw) : fw_(fw) {}
    void run(const TickInfo& tick) override { (fw_.*Method)(tick); }

   private:
    Firmware& fw_;
  };

  void read_can();
  /// A committed parameter change into the parts that use it (a task boundary).
  void apply_params();
  /// One GMB_ParamReq of the queue answered (ParamLink), before apply_params().
  void answer_param_request();
  /// The saved set over config (start()); sets store_status_.
  void load_saved_params(FirmwareConfig& config, std::uint64_t min_period_ns);
  /// The bias store's record (start()); sets bias_store_status_ and saved_bias_.
  void load_saved_bias();
  /// The changed keys into out: their length, or kTooLarge.
  [[nodiscard]] gimbal::Result<std::size_t, SaveError> encode_params(std::span<std::uint8_t> out);
  [[nodiscard]] std::uint16_t param_schema_version() const;
  /// The bias record of now, if the policy allows a save (health task, save_bias()).
  [[nodiscard]] gimbal::Result<est::SavedBias, SaveError> bias_to_save();
  /// One observation of the temperature model, every observe_period_s while converged.
  void observe_temperature(std::uint64_t now_ns);
  /// The health task's part of the saves: Saves on CAN and the periodic bias save asked for,
  /// written here unless the platform has a writer, their results taken and answered.
  void run_saves(std::uint64_t now_ns);
  /// The saved bias's prior, once, before the first alignment (estimator task).
  void offer_warm_prior();
  /// The wall clock's Unix time; an error without a clock, or a time that is not finite.
  [[nodiscard]] gimbal::Result<double, hal::Error> wall_time_s();
  void handle_commands(std::uint64_t now_ns);
  [[nodiscard]] drivers::can::CmdResult tune_command(const drivers::can::CmdTune& cmd,
                                                     std::uint64_t now_ns);
  /// TUNE: the run's excitation added to its axis's torque (clamped to the amplifier's limit),
  /// its limits watched, its end passed to the mode machine; outside TUNE: the run stopped.
  void apply_tuning(const ModeOutputs& out, std::uint64_t now_ns, hal::TorqueCommand& cmd);
  void read_dtg(const TickInfo& tick);
  void read_encoders(std::uint64_t now_ns);
  void run_loop(std::uint64_t now_ns, std::uint64_t periods);
  void apply_mode_outputs();
  void restart_drivers();
  [[nodiscard]] ModeConditions mode_conditions() const;
  /// The steps' counters into counters_.
  void sync_counters();

  FirmwareDevices dev_;
  FirmwareConfig config_{};
  ConfigProblem problem_{};
  bool started_ = false;
  std::uint64_t start_ns_ = 0;
  std::uint64_t inner_period_ns_ = 0;
  std::uint32_t dtg_divider_ = 1;

  std::optional<drivers::dtg::DtgDriver> dtg_;
  drivers::dtg::DtgDriverConfig dtg_at_start_{};  ///< what restart_drivers() rebuilds it with
  std::optional<drivers::encoder::EncoderDriver> encoders_;
  drivers::can::GimbalReceiver receiver_;
  InsInput ins_;
  InnerLoopStep loop_;
  EstimatorStep estimator_;
  TelemetryPublisher telemetry_;
  ModeMachine modes_;
  TuningRun tune_;
  HealthMonitor health_;
  Scheduler scheduler_;
  ParamService params_;
  ParamLink param_link_;
  std::array<std::uint8_t, kStoreSlotBytes> store_scratch_{};  ///< the store's scratch
  std::array<std::uint8_t, kStoreSlotBytes> store_payload_{};
  StoreStatus store_status_ = StoreStatus::kNoStore;
  std::array<char, params::kNameCapacity> store_key_{};
  std::uint16_t store_keys_loaded_ = 0;
  // Saves handed to the writer (service_store()); the scratch is the writer's alone.
  std::array<std::uint8_t, kStoreSlotBytes> param_write_buf_{};
  PendingWrite param_write_{param_write_buf_};
  std::uint32_t param_saves_in_write_ = 0;  ///< Saves on CAN the write in flight answers
  std::array<std::uint8_t, kBiasRecordBytes> bias_write_buf_{};
  PendingWrite bias_write_{bias_write_buf_};
  std::array<std::uint8_t, kStoreSlotBytes> writer_scratch_{};
  // The warm start.
  StoreStatus bias_store_status_ = StoreStatus::kNoStore;
  std::optional<est::SavedBias> saved_bias_;
  bool warm_prior_decided_ = false;
  bool bias_saved_once_ = false;
  std::uint64_t last_bias_save_ns_ = 0;
  bool dtg_temperature_known_ = false;
  bool compensate_temperature_ = false;  ///< config_.temperature.compensate at start()
  double dtg_temperature_c_ = 0.0;
  TemperatureModel temp_model_{};
  Eigen::Vector2d dtg_feed_forward_rad_s_ = Eigen::Vector2d::Zero();  ///< at the last sample
  std::uint64_t last_observation_ns_ = 0;
  bool observed_once_ = false;
  WarmStartCounters warm_{};
  MemberTask<&Firmware::inner_task> inner_runner_{*this};
  MemberTask<&Firmware::estimator_task> estimator_runner_{*this};
  MemberTask<&Firmware::telemetry_task> telemetry_runner_{*this};
  MemberTask<&Firmware::health_task> health_runner_{*this};

  // Inner-loop state.
  InnerState inner_{};
  bool have_encoders_ = false;
  bool drivers_up_ = false;  ///< the drivers have been ready since the last (re)start
  double held_q_rad_s_ = 0.0;
  double held_r_rad_s_ = 0.0;
  std::uint64_t last_inner_index_ = 0;
  bool have_inner_index_ = false;
  StallErrorModel stall_{};  ///< the attitude error of a skipped deadline, for the estimator

  std::uint32_t estimator_step_ = 0;
  double last_nis_ = 0.0;
  std::uint64_t ins_rejects_seen_ = 0;

  // Commands.
  std::uint32_t cmd_mode_updates_ = 0;
  std::uint32_t cmd_cage_updates_ = 0;
  std::uint32_t cmd_tune_updates_ = 0;
  std::uint32_t cmd_can_rejects_seen_ = 0;
  std::uint32_t cmd_can_range_seen_ = 0;
  drivers::can::CmdResult last_cmd_result_ = drivers::can::CmdResult::kNone;

  FirmwareCounters counters_{};
};

}  // namespace gimbal::fw
