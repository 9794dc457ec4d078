#include "adcs/wheel/emulator/simulated_wheel.h"

#include <cmath>

#include "adcs/common/wheel_model.h"

namespace adcs::wheel {

void SimulatedWheel::CommandTorque(double torque_cmd_nm) noexcept {
  torque_cmd_nm_ = torque_cmd_nm;
  holding_ = false;
}

void SimulatedWheel::CommandSpeed(double speed_ref_radps) noexcept {
  speed_ref_radps_ = speed_ref_radps;
  holding_ = false;
}

void SimulatedWheel::Hold() noexcept { holding_ = true; }

void SimulatedWheel::Step(double dt_s, bool stuck) noexcept {
  if (stuck) {
    torque_nm_ = momentum_nms_ = speed_radps_ = 0.0;
    limited_ = false;
    return;
  }
  double demand_nm = 0.0;
  if (!holding_) {
    demand_nm = profile_.mode == WheelMode::kTorque
                    ? torque_cmd_nm_
                    : profile_.rotor_inertia_kgm2 * (speed_ref_radps_ - speed_radps_) /
                          profile_.speed_loop_time_constant_s;
  }
  const double limited_nm = adcs::LimitWheelTorque(demand_nm, profile_.torque_limit_nm);
  limited_ = std::abs(demand_nm) > profile_.torque_limit_nm;
  momentum_nms_ += torque_nm_ * dt_s;
  torque_nm_ += adcs::WheelTorqueRate(torque_nm_, limited_nm, profile_.time_constant_s) * dt_s;
  speed_radps_ = adcs::WheelSpeed(momentum_nms_, profile_.rotor_inertia_kgm2);
}

}  // namespace adcs::wheel
