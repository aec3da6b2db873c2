// Fixed-step RK4 integration of the gimbal dynamics with the base motion sampled at the
// stage times, torques held over the step (zero-order hold, as the amplifiers do).
#pragma once

#include "gimbal/plant/drive_train.hpp"
#include "gimbal/plant/gimbal_dynamics.hpp"

namespace gimbal::sim::plant {

/// base_at(t_s) -> BaseMotion. Called at t, t + h/2 (twice reused) and t + h.
template <typename BaseAt>
[[nodiscard]] GimbalState rk4_step(const GimbalDynamics& dyn, const GimbalState& s, double t_s,
                                   double h_s, const JointTorques& u, BaseAt&& base_at);

/// The gimbal with its drive train (drive_train.hpp), the motor torques held over the step. A
/// rigid drive train takes the rk4_step above, so its result is that one's bit for bit.
template <typename BaseAt>
[[nodiscard]] PlantState rk4_step(const GimbalDynamics& dyn, const DriveTrain& drive,
                                  const PlantState& s, double t_s, double h_s,
                                  const JointTorques& motor, BaseAt&& base_at);

}  // namespace gimbal::sim::plant

#include "gimbal/plant/integrator_impl.hpp"
