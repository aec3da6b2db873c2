// SimBoard: the gimbal electronics and the world around them, for the firmware to run on.
// It owns the plant (platform/sim/plant), the vehicle motion and the byte-level simulated devices
// of platform/sim, and offers them through the hal interfaces the firmware takes:
//
//   dtg_spi()        SimDtgDevice  (hal::SpiDevice), fed with the plant's w_m_0_m, sampling
//                    at the highest ODR whose period is a whole multiple of the inner period
//   encoder_edges()  SimEncoderSource (hal::GpioEdgeSource), edges from the joint angles
//   torque()         SimTorqueOutput (hal::TorqueOutput), the plant's joint torques
//   gimbal_can()     a node on a simulated CAN wire that also carries the INS (SimInsNode)
//                    and a host node (host_can(): commands in, telemetry out); absent with
//                    Can::kExternal (the firmware then talks to a real bus, e.g. vcan0, and the
//                    INS comes from elsewhere)
//
// Time: advance_to(t) (sim::SimWorld, called by the tick waiter before each tick)
// moves the world to clock time t. Scenario time is clock time minus the scenario epoch:
// - lock-step: the world is held at the scenario's initial state (the gimbal unpowered, the
//   INS silent) until start_scenario(epoch) is called, which the runner does at the tick
//   the firmware first enables the amplifiers; that tick is scenario t = 0;
// - real time (gimbal-fw-sim): start_scenario() is called before the first tick
//   with the agreed epoch, and the world runs from then on at scenario t = clock - epoch
//   (negative before the epoch: the motion is analytic).
// Per step: the plant from the last time to t with the
// torque the amplifiers apply (the joints resting on the gimbal's mechanical stops, elevation
// -20..+60 deg and azimuth +-170 deg as fw::ModeConfig names them, if they get there), then the DTG
// over the step with the trapezoid of w_m_0_m, the encoder edges up to t, and the INS message due
// at t onto the wire. Host-only (tools/): allocates at construction, deterministic for a seed.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cstdint>
#include <expected>
#include <memory>
#include <optional>
#include <string>

#include "gimbal/drivers/dtg/dtg_driver.hpp"
#include "gimbal/drivers/encoder/encoder_config.hpp"
#include "gimbal/estimator/frames.hpp"
#include "gimbal/hal/tick_waiter.hpp"
#include "gimbal/plant/gimbal_dynamics.hpp"
#include "gimbal/platform/sim/sim_clock.hpp"
#include "gimbal/platform/sim/sim_cpu.hpp"
#include "gimbal/platform/sim/sim_dtg_device.hpp"
#include "gimbal/platform/sim/sim_encoder_source.hpp"
#include "gimbal/platform/sim/sim_ins_node.hpp"
#include "gimbal/platform/sim/sim_tick_waiter.hpp"
#include "gimbal/platform/sim/sim_torque_output.hpp"
#include "gimbal/scenario/config.hpp"
#include "gimbal/scenario/motion.hpp"
#include "gimbal/scenario/sensors/ins_model.hpp"
#include "gimbal/sim/can/sim_can_bus.hpp"

namespace gimbal::sim::lockstep {

inline constexpr std::uint32_t kEncoderLines = 10000;  ///< per simulated encoder disk

class SimBoard final : public sim::SimWorld {
 public:
  enum class Can : std::uint8_t { kSimulated, kExternal };

  /// The DTG samples at the highest output data rate (4000, 2000, 1000, 500 Hz) whose period
  /// is a whole multiple of the inner period (8 kHz inner: 4 kHz, read every 2nd tick; 2 kHz:
  /// 2 kHz); the board advances it by the inner step. Refuses an inner rate that no output
  /// rate's period is a whole multiple of (e.g. 3 kHz, or below 500 Hz), and an invalid config.
  [[nodiscard]] static std::expected<std::unique_ptr<SimBoard>, std::string> create(
      const sim::SimConfig& config, Can can = Can::kSimulated);

  void advance_to(std::uint64_t t_ns) override;

  /// Before anything else in real time: the board's clock starts at t_ns (the platform's
  /// monotonic time), the world still held at its initial state.
  void begin_at(std::uint64_t t_ns);
  /// Scenario t = 0 at clock time epoch_ns (see the header comment).
  void start_scenario(std::uint64_t epoch_ns);
  [[nodiscard]] bool started() const { return started_; }
  [[nodiscard]] double scenario_time_s() const;
  [[nodiscard]] std::uint64_t epoch_ns() const { return epoch_ns_; }

  // The devices, for the firmware.
  [[nodiscard]] sim::SimClock& clock() { return clock_; }
  [[nodiscard]] sim::SimDtgDevice& dtg_spi() { return dtg_; }
  [[nodiscard]] sim::SimEncoderSource& encoder_edges() { return encoders_; }
  [[nodiscard]] sim::SimTorqueOutput& torque() { return torque_; }
  [[nodiscard]] sim::can::SimCanNode& gimbal_can() { return *gimbal_port_; }
  [[nodiscard]] sim::can::SimCanNode& host_can() { return *host_port_; }
  [[nodiscard]] sim::can::SimCanWire& wire() { return *wire_; }
  [[nodiscard]] bool has_can() const { return wire_ != nullptr; }
  /// The INS node (null before start_scenario() and with Can::kExternal), for its faults.
  [[nodiscard]] sim::SimInsNode* ins_node() { return ins_node_ ? &*ins_node_ : nullptr; }
  /// The processor's stalls (lock-step: the runner's SimTickWaiter consults it).
  [[nodiscard]] sim::SimCpu& cpu() { return cpu_; }
  [[nodiscard]] const sim::SimCpu& cpu() const { return cpu_; }

  /// Driver settings that match these devices (ODR, filter; encoder lines and offsets).
  [[nodiscard]] const drivers::dtg::DtgDriverConfig& dtg_driver_config() const { return dtg_cfg_; }
  [[nodiscard]] const drivers::encoder::EncoderDriverConfig& encoder_driver_config() const {
    return enc_setup_.driver;
  }

  // The truth now (after the last advance_to).
  [[nodiscard]] const sim::plant::GimbalState& state() const { return state_; }
  [[nodiscard]] const sim::MotionSample& motion_sample() const { return ms_; }
  [[nodiscard]] const est::JointAngles& joints_true() const { return joints_; }
  [[nodiscard]] Eigen::Matrix3d C_0_n() const;
  [[nodiscard]] Eigen::Vector2d dtg_bias_rad_s() const { return dtg_.model().true_bias_rad_s(); }
  [[nodiscard]] const sim::VehicleMotion& motion() const { return motion_; }
  [[nodiscard]] const sim::SimConfig& config() const { return config_; }
  [[nodiscard]] std::uint64_t ins_samples_sent() const { return ins_sent_; }
  [[nodiscard]] bool plant_finite() const { return plant_finite_; }

  /// Fault injection on the simulated wire (kSimulated only): the next n frames with this
  /// identifier are lost.
  [[nodiscard]] bool drop_frames(std::uint16_t id, std::uint32_t n);
  /// Stops (or restarts) the INS messages: a silence on the bus.
  void set_ins_silent(bool silent) { ins_silent_ = silent; }

 private:
  struct EncoderSetup {
    sim::SimEncoderConfig source;
    drivers::encoder::EncoderDriverConfig driver;
  };
  [[nodiscard]] static EncoderSetup encoder_setup(const std::array<double, 3>& angles0_rad);

  explicit SimBoard(const sim::SimConfig& config);

  sim::SimConfig config_;
  double T_s_ = 0.0;
  std::uint64_t T_ns_ = 0;
  sim::VehicleMotion motion_;
  sim::plant::GimbalDynamics dyn_;
  sim::plant::GimbalState state_{};
  sim::plant::DriveState drive_state_{};  ///< the shafts' twist ([truth] drive modes)
  sim::MotionSample ms_{};
  est::JointAngles joints_{};
  Eigen::Vector3d w_prev_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d w0_ = Eigen::Vector3d::Zero();
  std::array<double, 3> angles0_{};
  EncoderSetup enc_setup_;

  sim::SimClock clock_{0};
  sim::SimCpu cpu_;
  sim::SimDtgDevice dtg_;
  sim::SimEncoderSource encoders_;
  sim::SimTorqueOutput torque_;
  std::unique_ptr<sim::can::SimCanWire> wire_;
  std::unique_ptr<sim::can::SimCanNode> ins_port_;
  std::unique_ptr<sim::can::SimCanNode> gimbal_port_;
  std::unique_ptr<sim::can::SimCanNode> host_port_;
  std::optional<sim::SimInsNode> ins_node_;
  sim::InsModel ins_;
  drivers::dtg::DtgDriverConfig dtg_cfg_{};

  bool started_ = false;
  bool plant_finite_ = true;
  bool ins_silent_ = false;
  std::uint64_t epoch_ns_ = 0;
  std::uint64_t ins_sent_ = 0;
};

}  // namespace gimbal::sim::lockstep
