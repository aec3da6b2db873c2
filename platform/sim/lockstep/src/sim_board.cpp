#include "gimbal/lockstep/sim_board.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numbers>

#include "gimbal/closed_loop/loop_steps.hpp"
#include "gimbal/drivers/can/messages.hpp"
#include "gimbal/firmware/modes/mode_machine.hpp"

namespace gimbal::sim::lockstep {

namespace {

namespace dtg = drivers::dtg;
namespace enc = drivers::encoder;
namespace psim = sim;

constexpr std::size_t kCanRxQueue = 256;

/// The gimbal's mechanical stops (the ones fw::ModeConfig's cage limits name): a joint that
/// reaches one stays on it, its rate into the stop gone (an inelastic stop). Only a gimbal with
/// its torques off for long (SAFE on a moving vehicle) gets there.
void rest_on_stops(sim::plant::GimbalState& s) {
  const fw::ModeConfig stops{};
  auto stop = [](double& angle, double& rate, double lo, double hi) {
    if (angle < lo) {
      angle = lo;
      rate = std::max(rate, 0.0);
    } else if (angle > hi) {
      angle = hi;
      rate = std::min(rate, 0.0);
    }
  };
  stop(s.theta_m_rad, s.theta_m_rate_rad_s, stops.cage_theta_m_min_rad, stops.cage_theta_m_max_rad);
  stop(s.psi_m_rad, s.psi_m_rate_rad_s, stops.cage_psi_m_min_rad, stops.cage_psi_m_max_rad);
}

std::optional<dtg::Odr> odr_for(std::uint64_t inner_period_ns) {
  dtg::Odr o{};
  return dtg::highest_odr_for_inner_period_ns(inner_period_ns, o) ? std::optional<dtg::Odr>(o)
                                                                  : std::nullopt;
}

std::uint64_t inner_period_ns(const sim::ScenarioConfig& s) {
  return static_cast<std::uint64_t>(std::llround(sim::inner_period_s(s) * 1e9));
}

psim::SimDtgConfig dtg_device_config(const sim::SimConfig& c, dtg::Odr odr) {
  psim::SimDtgConfig d;
  d.odr = odr;
  d.errors = c.sensors.dtg;
  d.errors.quantization_rad_s = 0.0;  // the frame's LSB quantizes
  d.seed = c.scenario.seed;
  return d;
}

}  // namespace

std::expected<std::unique_ptr<SimBoard>, std::string> SimBoard::create(const sim::SimConfig& config,
                                                                       Can can) {
  if (auto ok = sim::validate_config(config); !ok) {
    return std::unexpected(ok.error());
  }
  const double T = sim::inner_period_s(config.scenario);
  const std::uint64_t T_ns = inner_period_ns(config.scenario);
  const std::optional<dtg::Odr> odr = odr_for(T_ns);
  if (!odr || std::abs(static_cast<double>(T_ns) * 1e-9 - T) > 1e-15) {
    return std::unexpected(fmt::format(
        "simulated board: inner rate {} Hz: no DTG output data rate (500, 1000, 2000, 4000 Hz) "
        "has a period that is a whole multiple of the inner period",
        config.scenario.inner_rate_hz));
  }
  std::unique_ptr<SimBoard> b(new SimBoard(config));
  b->T_s_ = T;
  b->T_ns_ = T_ns;
  b->dtg_cfg_.odr = *odr;
  b->dtg_cfg_.filter = dtg::widest_filter_for(*odr);
  if (can == Can::kSimulated) {
    b->wire_ = std::make_unique<sim::can::SimCanWire>(b->clock_);
    b->ins_port_ = std::make_unique<sim::can::SimCanNode>(*b->wire_, kCanRxQueue);
    b->gimbal_port_ = std::make_unique<sim::can::SimCanNode>(*b->wire_, kCanRxQueue);
    b->host_port_ = std::make_unique<sim::can::SimCanNode>(*b->wire_, 4096);
  }
  return b;
}

SimBoard::EncoderSetup SimBoard::encoder_setup(const std::array<double, 3>& angles0_rad) {
  // Encoders without index, each disk mounted so that the start angle is a cell centre; the
  // driver's offset is that cell's lower boundary.
  const double count_rad = 2.0 * std::numbers::pi / (4.0 * kEncoderLines);
  EncoderSetup s;
  for (std::size_t i = 0; i < enc::kEncoderCount; ++i) {
    const double cell0 = angles0_rad[i] - 0.5 * count_rad;
    psim::SimEncoderChannel& ch = s.source.channels[i];
    ch.has_index = false;
    ch.lines_per_rev = kEncoderLines;
    ch.direction = 1;
    ch.index_angle_rad = cell0;
    enc::EncoderConfig& e = s.driver.encoders[i];
    e.line_a = ch.line_a;
    e.line_b = ch.line_b;
    e.line_index = ch.line_index;
    e.has_index = false;
    e.lines_per_rev = kEncoderLines;
    e.direction = 1;
    e.offset_rad = cell0;
  }
  return s;
}

SimBoard::SimBoard(const sim::SimConfig& config)
    : config_(config),
      motion_(config.scenario.motion, config.scenario.motion_track,
              config.scenario.earth_rate_enabled, config.scenario.latitude_rad),
      dyn_(sim::true_plant(config)),
      state_{config.scenario.initial_psi_m_rad, config.scenario.initial_theta_m_rad,
             config.scenario.initial_psi_m_rate_rad_s, config.scenario.initial_theta_m_rate_rad_s},
      ms_(motion_.sample(0.0)),
      joints_{ms_.psi_t.angle_rad, state_.psi_m_rad, state_.theta_m_rad},
      w_prev_(dyn_.kinematics(state_, sim::base_motion(ms_)).w_m_0_m_rad_s),
      w0_(w_prev_),
      angles0_{joints_.psi_t_rad, joints_.psi_m_rad, joints_.theta_m_rad},
      enc_setup_(encoder_setup(angles0_)),
      dtg_(dtg_device_config(
          config, odr_for(inner_period_ns(config.scenario)).value_or(dtg::Odr::k2000Hz))),
      encoders_(enc_setup_.source),
      ins_(config.sensors.ins, config.scenario.seed) {
  encoders_.reset(clock_.time_ns(), angles0_);
}

double SimBoard::scenario_time_s() const {
  const auto now = static_cast<double>(clock_.time_ns());
  return (now - static_cast<double>(epoch_ns_)) * 1e-9;
}

Eigen::Matrix3d SimBoard::C_0_n() const { return motion_.C_0_n(scenario_time_s()); }

void SimBoard::begin_at(std::uint64_t t_ns) {
  if (started_ || !clock_.set_ns(t_ns)) {
    return;
  }
  encoders_.reset(t_ns, angles0_);
}

void SimBoard::start_scenario(std::uint64_t epoch_ns) {
  started_ = true;
  epoch_ns_ = epoch_ns;
  if (wire_) {
    psim::SimInsNodeConfig c;
    c.scenario_epoch_ns = epoch_ns;
    ins_node_.emplace(*ins_port_, c);
  }
}

bool SimBoard::drop_frames(std::uint16_t id, std::uint32_t n) {
  if (!wire_) {
    return false;
  }
  return wire_
      ->add_fault({.kind = sim::can::FaultKind::kDrop, .id = id, .id_mask = 0x7FF, .count = n})
      .has_value();
}

void SimBoard::advance_to(std::uint64_t t_ns) {
  while (clock_.time_ns() < t_ns) {
    const std::uint64_t from_ns = clock_.time_ns();
    const std::uint64_t dt_ns = std::min<std::uint64_t>(T_ns_, t_ns - from_ns);
    const std::uint64_t to_ns = from_ns + dt_ns;
    if (!started_) {
      // Held at the initial state until the scenario starts.
      clock_.set_ns(to_ns);
      dtg_.advance(dt_ns, w0_);
      encoders_.advance(to_ns, angles0_);
      continue;
    }
    const double t0 = (static_cast<double>(from_ns) - static_cast<double>(epoch_ns_)) * 1e-9;
    const double dt = static_cast<double>(dt_ns) * 1e-9;
    const double t1 = t0 + dt;
    // Plant over [t0, t1] with the applied torque held.
    const hal::TorqueCommand applied = torque_.applied();
    const sim::plant::JointTorques torque{applied.tau_a_N_m, applied.tau_e_N_m};
    auto base_at = [this](double t_s) { return sim::base_motion(motion_.sample(t_s)); };
    const int substeps = config_.scenario.plant_substeps;
    plant_finite_ = sim::closed_loop::advance_plant(dyn_, config_.truth.drive, state_, drive_state_,
                                                    t0, dt / substeps, substeps, torque, base_at) &&
                    plant_finite_;
    rest_on_stops(state_);
    clock_.set_ns(to_ns);
    ms_ = motion_.sample(t1);
    joints_ = {ms_.psi_t.angle_rad, state_.psi_m_rad, state_.theta_m_rad};
    const Eigen::Vector3d w = dyn_.kinematics(state_, sim::base_motion(ms_)).w_m_0_m_rad_s;
    dtg_.advance(dt_ns, 0.5 * (w_prev_ + w));
    w_prev_ = w;
    const std::array<double, 3> angles = {joints_.psi_t_rad, joints_.psi_m_rad,
                                          joints_.theta_m_rad};
    encoders_.advance(to_ns, angles);
    if (ins_node_ && t1 >= 0.0) {
      if (auto msg = ins_.poll(t1, motion_)) {
        if (!ins_silent_) {
          (void)ins_node_->send(*msg);  // refusals are counted by the node and the bus
          ++ins_sent_;
        }
      }
    }
  }
}

}  // namespace gimbal::sim::lockstep
