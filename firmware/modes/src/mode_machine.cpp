#include "gimbal/firmware/modes/mode_machine.hpp"

#include <cmath>

namespace gimbal::fw {
namespace {

constexpr std::uint32_t kModeReqSafe = static_cast<std::uint32_t>(Mode::kSafe);

[[nodiscard]] constexpr std::size_t index(Mode m) { return static_cast<std::size_t>(m); }

[[nodiscard]] bool finite_range(double lo, double hi) {
  return std::isfinite(lo) && std::isfinite(hi) && lo < hi;
}

[[nodiscard]] bool inside(double v, double lo, double hi) {
  return std::isfinite(v) && v >= lo && v <= hi;
}

/// The modes in which the estimator is aligned and running, so a bias reset means something.
[[nodiscard]] bool bias_reset_legal(Mode m) {
  return m == Mode::kStabilize || m == Mode::kSlew || m == Mode::kCage;
}

[[nodiscard]] std::uint64_t elapsed_ns(std::uint64_t since_ns, std::uint64_t now_ns) {
  return now_ns >= since_ns ? now_ns - since_ns : 0;
}

}  // namespace

bool valid(const ModeConfig& c) {
  return finite_range(c.cage_psi_m_min_rad, c.cage_psi_m_max_rad) &&
         finite_range(c.cage_theta_m_min_rad, c.cage_theta_m_max_rad) &&
         inside(c.cage_psi_m_default_rad, c.cage_psi_m_min_rad, c.cage_psi_m_max_rad) &&
         inside(c.cage_theta_m_default_rad, c.cage_theta_m_min_rad, c.cage_theta_m_max_rad) &&
         std::isfinite(c.max_slew_rate_rad_s) && c.max_slew_rate_rad_s > 0.0;
}

const char* to_string(Mode m) {
  switch (m) {
    case Mode::kBoot:
      return "BOOT";
    case Mode::kAlign:
      return "ALIGN";
    case Mode::kStabilize:
      return "STABILIZE";
    case Mode::kSlew:
      return "SLEW";
    case Mode::kCage:
      return "CAGE";
    case Mode::kSafe:
      return "SAFE";
    case Mode::kTune:
      return "TUNE";
  }
  return "?";
}

const char* to_string(TransitionReason r) {
  switch (r) {
    case TransitionReason::kNone:
      return "none";
    case TransitionReason::kDriversReady:
      return "drivers ready";
    case TransitionReason::kAligned:
      return "aligned";
    case TransitionReason::kCommand:
      return "command";
    case TransitionReason::kFatalFault:
      return "fatal fault";
    case TransitionReason::kInsLostDuringAlign:
      return "INS lost during align";
    case TransitionReason::kEncodersLostDuringAlign:
      return "encoders lost during align";
    case TransitionReason::kAlignmentLost:
      return "alignment lost";
    case TransitionReason::kSlewCommandTimeout:
      return "slew command timeout";
    case TransitionReason::kBootTimeout:
      return "boot timeout";
    case TransitionReason::kSafeExitCommand:
      return "safe exit command";
    case TransitionReason::kTuneStart:
      return "tune start";
    case TransitionReason::kTuneDone:
      return "tune done";
    case TransitionReason::kTuneStopped:
      return "tune stopped";
    case TransitionReason::kTuneAborted:
      return "tune aborted";
  }
  return "?";
}

bool ModeMachine::configure(const ModeConfig& c) {
  if (!valid(c)) {
    return false;
  }
  config_ = c;
  cage_psi_m_rad_ = c.cage_psi_m_default_rad;
  cage_theta_m_rad_ = c.cage_theta_m_default_rad;
  return true;
}

void ModeMachine::reset(std::uint64_t now_ns) {
  mode_ = Mode::kBoot;
  last_reason_ = TransitionReason::kNone;
  mode_entered_ns_ = now_ns;
  last_command_ns_ = now_ns;
  transitions_ = 0;
  entries_ = {};
  entries_[index(Mode::kBoot)] = 1;
  held_mode_req_ = 0;
  hold_req_ = false;
  earth_fixed_req_ = false;
  bias_reset_level_ = false;
  slew_q_rad_s_ = 0.0;
  slew_r_rad_s_ = 0.0;
  cage_psi_m_rad_ = config_.cage_psi_m_default_rad;
  cage_theta_m_rad_ = config_.cage_theta_m_default_rad;
  tune_base_ = Mode::kStabilize;
  tune_aborts_ = 0;
  boot_armed_ = true;
  align_armed_ = true;
  ins_seen_in_align_ = false;
  encoders_seen_in_align_ = false;
  pending_bias_reset_ = false;
  pending_driver_restart_ = false;
  out_bias_reset_ = false;
  out_driver_restart_ = false;
}

void ModeMachine::enter(Mode m, TransitionReason r, std::uint64_t now_ns) {
  if (mode_ == Mode::kSlew && m != Mode::kSlew) {
    slew_q_rad_s_ = 0.0;
    slew_r_rad_s_ = 0.0;
  }
  mode_ = m;
  last_reason_ = r;
  mode_entered_ns_ = now_ns;
  ++transitions_;
  ++entries_[index(m)];
  if (m == Mode::kAlign) {
    align_armed_ = false;
    ins_seen_in_align_ = false;
    encoders_seen_in_align_ = false;
  }
  // A degradation forgets the operator's standing request, so a repeat of it is judged again
  // (and refused while illegal) instead of being taken as already done.
  if (m == Mode::kSafe || r == TransitionReason::kAlignmentLost ||
      r == TransitionReason::kSlewCommandTimeout) {
    held_mode_req_ = 0;
  }
  if (m == Mode::kSafe) {
    pending_bias_reset_ = false;
  }
}

void ModeMachine::step(const ModeConditions& c, std::uint64_t now_ns) {
  out_bias_reset_ = pending_bias_reset_;
  out_driver_restart_ = pending_driver_restart_;
  pending_bias_reset_ = false;
  pending_driver_restart_ = false;

  if (c.fatal_fault && mode_ != Mode::kSafe) {
    enter(Mode::kSafe, TransitionReason::kFatalFault, now_ns);
    return;
  }
  switch (mode_) {
    case Mode::kBoot:
      if (!c.drivers_ready) {
        boot_armed_ = true;
      }
      if (c.drivers_ready && boot_armed_) {
        enter(Mode::kAlign, TransitionReason::kDriversReady, now_ns);
      } else if (config_.boot_timeout_ns != 0 &&
                 elapsed_ns(mode_entered_ns_, now_ns) > config_.boot_timeout_ns) {
        enter(Mode::kSafe, TransitionReason::kBootTimeout, now_ns);
      }
      break;
    case Mode::kAlign:
      if (!c.estimator_aligned) {
        align_armed_ = true;
      }
      if (c.estimator_aligned && align_armed_) {
        enter(Mode::kStabilize, TransitionReason::kAligned, now_ns);
      } else if (c.estimator_aligned) {
        // stale "aligned" from before the request: wait for the estimator to drop it
      } else if (ins_seen_in_align_ && !c.ins_healthy) {
        enter(Mode::kAlign, TransitionReason::kInsLostDuringAlign, now_ns);
        align_armed_ = true;
      } else if (encoders_seen_in_align_ && !c.encoders_healthy) {
        enter(Mode::kAlign, TransitionReason::kEncodersLostDuringAlign, now_ns);
        align_armed_ = true;
      } else {
        ins_seen_in_align_ = ins_seen_in_align_ || c.ins_healthy;
        encoders_seen_in_align_ = encoders_seen_in_align_ || c.encoders_healthy;
      }
      break;
    case Mode::kStabilize:
      if (!c.estimator_aligned) {
        enter(Mode::kAlign, TransitionReason::kAlignmentLost, now_ns);
        align_armed_ = true;
      }
      break;
    case Mode::kSlew:
      if (!c.estimator_aligned) {
        enter(Mode::kAlign, TransitionReason::kAlignmentLost, now_ns);
        align_armed_ = true;
      } else if (config_.slew_command_timeout_ns != 0 &&
                 elapsed_ns(last_command_ns_, now_ns) > config_.slew_command_timeout_ns) {
        enter(Mode::kStabilize, TransitionReason::kSlewCommandTimeout, now_ns);
      }
      break;
    case Mode::kTune:  // the base mode's automatic exit; CAGE's loop has none but SAFE
      if (tune_base_ == Mode::kStabilize && !c.estimator_aligned) {
        enter(Mode::kAlign, TransitionReason::kAlignmentLost, now_ns);
        align_armed_ = true;
      }
      break;
    case Mode::kCage:  // the cage loop needs only the encoders: no automatic exit but SAFE
    case Mode::kSafe:  // left only by command
      break;
  }
}

CmdResult ModeMachine::mode_request(Mode target, const ModeConditions& c, std::uint64_t now_ns) {
  if (target == mode_) {
    return CmdResult::kAccepted;
  }
  if (c.fatal_fault) {
    return CmdResult::kRejectedTransition;
  }
  // TUNE too: a mode request ends the run, as the operator takes the gimbal back.
  const bool operating = mode_ == Mode::kStabilize || mode_ == Mode::kSlew ||
                         mode_ == Mode::kCage || mode_ == Mode::kTune;
  switch (target) {
    case Mode::kAlign:
      if (mode_ == Mode::kSafe) {
        enter(Mode::kBoot, TransitionReason::kSafeExitCommand, now_ns);
        boot_armed_ = false;
        pending_driver_restart_ = true;
        return CmdResult::kAccepted;
      }
      if (operating) {
        enter(Mode::kAlign, TransitionReason::kCommand, now_ns);
        return CmdResult::kAccepted;
      }
      return CmdResult::kRejectedTransition;  // BOOT: ALIGN follows by itself
    case Mode::kStabilize:
    case Mode::kSlew:
      if (operating && c.estimator_aligned) {
        enter(target, TransitionReason::kCommand, now_ns);
        return CmdResult::kAccepted;
      }
      return CmdResult::kRejectedTransition;
    case Mode::kCage:
      if ((mode_ == Mode::kStabilize || mode_ == Mode::kSlew || mode_ == Mode::kTune) &&
          c.encoders_healthy) {
        enter(Mode::kCage, TransitionReason::kCommand, now_ns);
        return CmdResult::kAccepted;
      }
      return CmdResult::kRejectedTransition;
    case Mode::kBoot:  // not requestable (ModeReq 0 means no change)
    case Mode::kSafe:  // handled before
    case Mode::kTune:  // by tune_command() only (ModeReq stops at 5)
      break;
  }
  return CmdResult::kRejectedTransition;
}

CmdResult ModeMachine::tune_command(bool start, const ModeConditions& c, std::uint64_t now_ns) {
  if (!start) {
    if (mode_ == Mode::kTune) {
      enter(tune_base_, TransitionReason::kTuneStopped, now_ns);
    }
    return CmdResult::kAccepted;
  }
  if (!tune_start_legal(c)) {
    return CmdResult::kRejectedTransition;
  }
  tune_base_ = mode_;
  enter(Mode::kTune, TransitionReason::kTuneStart, now_ns);
  return CmdResult::kAccepted;
}

bool ModeMachine::tune_start_legal(const ModeConditions& c) const {
  const bool from_stabilize = mode_ == Mode::kStabilize && c.estimator_aligned;
  const bool from_cage = mode_ == Mode::kCage && c.encoders_healthy;
  return !c.fatal_fault && (from_stabilize || from_cage);
}

void ModeMachine::tune_finished(bool aborted, std::uint64_t now_ns) {
  if (mode_ != Mode::kTune) {
    return;
  }
  if (aborted) {
    ++tune_aborts_;
  }
  enter(tune_base_, aborted ? TransitionReason::kTuneAborted : TransitionReason::kTuneDone, now_ns);
}

CmdResult ModeMachine::command(const drivers::can::CmdMode& cmd, const ModeConditions& c,
                               std::uint64_t now_ns) {
  // SAFE is never refused, whatever else the frame holds; the rest of the frame is ignored.
  if (cmd.mode_req == kModeReqSafe) {
    if (mode_ != Mode::kSafe) {
      enter(Mode::kSafe, TransitionReason::kCommand, now_ns);
    }
    held_mode_req_ = kModeReqSafe;
    last_command_ns_ = now_ns;
    return CmdResult::kAccepted;
  }
  if (cmd.mode_req > kModeReqSafe || !std::isfinite(cmd.slew_q_rad_s) ||
      !std::isfinite(cmd.slew_r_rad_s) ||
      std::fabs(cmd.slew_q_rad_s) > config_.max_slew_rate_rad_s ||
      std::fabs(cmd.slew_r_rad_s) > config_.max_slew_rate_rad_s) {
    return CmdResult::kRejectedRange;
  }
  const bool bias_reset_edge = cmd.bias_reset && !bias_reset_level_;
  const bool repeat = cmd.mode_req == 0 || cmd.mode_req == held_mode_req_;
  const Mode target = repeat ? mode_ : static_cast<Mode>(cmd.mode_req);
  // Judge the whole frame before changing anything: a refused frame changes nothing.
  if (bias_reset_edge && (!bias_reset_legal(mode_) || !bias_reset_legal(target))) {
    return CmdResult::kRejectedTransition;
  }
  if (!repeat) {
    const CmdResult r = mode_request(target, c, now_ns);
    if (r != CmdResult::kAccepted) {
      return r;
    }
  }
  held_mode_req_ = cmd.mode_req;  // 0 clears it: a later request is judged again
  hold_req_ = cmd.hold;
  earth_fixed_req_ = cmd.earth_fixed;
  bias_reset_level_ = cmd.bias_reset;
  slew_q_rad_s_ = cmd.slew_q_rad_s;
  slew_r_rad_s_ = cmd.slew_r_rad_s;
  last_command_ns_ = now_ns;
  if (bias_reset_edge) {
    pending_bias_reset_ = true;
  }
  return CmdResult::kAccepted;
}

CmdResult ModeMachine::cage_command(const drivers::can::CmdCage& cmd) {
  if (!inside(cmd.az_rad, config_.cage_psi_m_min_rad, config_.cage_psi_m_max_rad) ||
      !inside(cmd.el_rad, config_.cage_theta_m_min_rad, config_.cage_theta_m_max_rad)) {
    return CmdResult::kRejectedRange;
  }
  cage_psi_m_rad_ = cmd.az_rad;
  cage_theta_m_rad_ = cmd.el_rad;
  return CmdResult::kAccepted;
}

ModeOutputs ModeMachine::outputs() const {
  ModeOutputs o{};
  switch (mode_) {
    case Mode::kAlign:
      o.torque_enabled = true;
      o.request_align = true;
      break;
    case Mode::kStabilize:
      o.torque_enabled = true;
      o.bias_correction = true;
      o.hold_active = hold_req_;
      o.earth_fixed = earth_fixed_req_;
      break;
    case Mode::kSlew:
      o.torque_enabled = true;
      o.bias_correction = true;
      o.earth_fixed = earth_fixed_req_;
      break;
    case Mode::kCage:
      o.torque_enabled = true;
      break;
    case Mode::kTune:  // the base mode's loop, plus the excitation
      o.torque_enabled = true;
      o.bias_correction = tune_base_ == Mode::kStabilize;
      o.hold_active = tune_base_ == Mode::kStabilize && hold_req_;
      o.earth_fixed = tune_base_ == Mode::kStabilize && earth_fixed_req_;
      o.tune_active = true;
      break;
    case Mode::kBoot:
    case Mode::kSafe:
      break;
  }
  o.request_bias_reset = out_bias_reset_;
  o.request_driver_restart = out_driver_restart_;
  return o;
}

std::uint64_t ModeMachine::time_in_mode_ns(std::uint64_t now_ns) const {
  return elapsed_ns(mode_entered_ns_, now_ns);
}

std::uint32_t ModeMachine::entries(Mode m) const {
  const std::size_t i = index(m);
  return i < kModeCount ? entries_[i] : 0;
}

double ModeMachine::slew_q_rad_s() const { return mode_ == Mode::kSlew ? slew_q_rad_s_ : 0.0; }
double ModeMachine::slew_r_rad_s() const { return mode_ == Mode::kSlew ? slew_r_rad_s_ : 0.0; }

}  // namespace gimbal::fw
