#include "adcs/plant/metrics.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "adcs/plant/rigid_body_plant.h"
#include "adcs/common/wheel_model.h"

namespace adcs::plant {
namespace {

constexpr double kReachingTol = 1e-3;           // |S_i| below this has reached the surface
constexpr double kReachingBandFraction = 0.01;  // of |S_i(0)|
constexpr double kChatterStart_s = 30.0;
constexpr double kChatterEnd_s = 60.0;
constexpr double kChatterMinTorque_nm = 1e-3;
constexpr double kPi = 3.14159265358979323846;

// Last time (start of the sample) the envelope exceeded `band`, +dt: the settling instant;
// -1 when the last sample still exceeds it (the run ended unsettled).
double LastExceedance(const std::vector<float>& envelope, long count, double band, double dt) {
  for (long i = count - 1; i >= 0; --i) {
    if (envelope[static_cast<std::size_t>(i)] > band) {
      return i == count - 1 ? -1.0 : static_cast<double>(i + 1) * dt;
    }
  }
  return 0.0;
}

std::string Axes(const Eigen::Array3i& flagged) {
  std::string s;
  for (int i = 0; i < 3; ++i) {
    if (!flagged(i)) continue;
    if (!s.empty()) s += ", ";
    s += "xyz"[i];
  }
  return s;
}

nlohmann::json Value(const EventTime& e) {
  return e.happened() ? nlohmann::json(*e.t_s) : nlohmann::json(nullptr);
}

}  // namespace

TrajectorySample SampleBeforeStep(ScenarioPlant& plant, const Eigen::Vector3d& wheel_torque_cmd_nm,
                                  const Eigen::Vector3d& sliding_variable) {
  const Scenario& sc = plant.scenario();
  TrajectorySample s;
  s.t_s = plant.time_s();
  s.state = plant.state();
  s.wheel_torque_cmd_nm = wheel_torque_cmd_nm;
  for (int i = 0; i < 3; ++i) {
    s.wheel_torque_applied_nm(i) =
        LimitWheelTorque(wheel_torque_cmd_nm(i), sc.plant.wheel_torque_limit_nm);
  }
  s.sliding_variable = sliding_variable;
  s.disturbance_nm = plant.DisturbanceNow();
  s.error = ComputeAttitudeError(s.state.q_IB(), s.state.w_IB_B(), sc.q_IR, sc.w_IR_B);
  return s;
}

MetricsAccumulator::MetricsAccumulator(const Scenario& scenario, CostWeights weights)
    : scenario_(scenario), weights_(weights), dt_s_(scenario.plant_step_s) {
  const auto steps =
      static_cast<std::size_t>(std::lround(scenario.duration_s / scenario.plant_step_s)) + 1;
  max_abs_q_e_.reserve(steps);
  max_abs_w_e_.reserve(steps);
  max_abs_q_e_.resize(steps, 0.0f);
  max_abs_w_e_.resize(steps, 0.0f);
  momentum0_I_ = RigidBodyPlant::InertialMomentum(scenario.initial, scenario.plant.J0_B);
}

void MetricsAccumulator::Add(const TrajectorySample& s) {
  const Eigen::Vector3d& q_e = s.error.q_e;
  const Eigen::Vector3d& w_e = s.error.w_e_radps;
  if (count_ == 0) max_abs_q_e0_ = q_e.cwiseAbs().maxCoeff();
  if (s.commanded && commanded_count_ == 0) s0_abs_ = s.sliding_variable.cwiseAbs();
  if (static_cast<std::size_t>(count_) < max_abs_q_e_.size()) {
    max_abs_q_e_[static_cast<std::size_t>(count_)] = static_cast<float>(q_e.cwiseAbs().maxCoeff());
    max_abs_w_e_[static_cast<std::size_t>(count_)] = static_cast<float>(w_e.cwiseAbs().maxCoeff());
  }
  // Eq. (30) and the control effort: left-rectangle rule over the step.
  const Eigen::Vector3d& T = s.wheel_torque_applied_nm;
  itae_rate_ += s.t_s * w_e.cwiseAbs().sum() * dt_s_;
  effort_ += T.squaredNorm() * dt_s_;
  ise_rate_ += w_e.squaredNorm() * dt_s_;
  itae_attitude_ += s.t_s * q_e.cwiseAbs().sum() * dt_s_;

  for (int i = 0; i < 3; ++i) {
    const double abs_s = std::abs(s.sliding_variable(i));
    if (s.commanded) {
      if (first_reach_s_(i) < 0.0 && abs_s < kReachingTol) first_reach_s_(i) = s.t_s;
      if (abs_s > kReachingBandFraction * s0_abs_(i)) last_band_exit_s_(i) = s.t_s + dt_s_;
    }
    // Chattering: sign changes between consecutive significant commands inside the window.
    if (s.t_s >= kChatterStart_s && s.t_s < kChatterEnd_s && std::abs(T(i)) > kChatterMinTorque_nm) {
      const double sign = T(i) > 0.0 ? 1.0 : -1.0;
      if (last_sign_(i) != 0.0 && sign != last_sign_(i)) ++sign_changes_;
      last_sign_(i) = sign;
    }
    max_wheel_speed_ = std::max(
        max_wheel_speed_,
        std::abs(WheelSpeed(s.state.h_w_B()(i), scenario_.plant.wheel_rotor_inertia_kgm2)));
  }
  if (s.commanded) {
    last_abs_s_ = s.sliding_variable.cwiseAbs();
    last_commanded_t_s_ = s.t_s;
    ++commanded_count_;
  }
  const Eigen::Vector3d H_I =
      RigidBodyPlant::InertialMomentum(s.state, scenario_.plant.J0_B);  // J0: see Finish
  max_momentum_drift_ = std::max(max_momentum_drift_, (H_I - momentum0_I_).norm());
  ++count_;
}

Metrics MetricsAccumulator::Finish(const PlantState& final_state, double wall_time_s) const {
  Metrics m;
  m.simulated_s = static_cast<double>(count_) * dt_s_;
  m.wall_time_s = wall_time_s;
  const long n = std::min<long>(count_, static_cast<long>(max_abs_q_e_.size()));
  const double w_peak =
      n > 0 ? *std::max_element(max_abs_w_e_.begin(), max_abs_w_e_.begin() + n) : 0.0;
  const auto settle = [&](double p) {
    const double q = LastExceedance(max_abs_q_e_, n, p * max_abs_q_e0_, dt_s_);
    const double w = LastExceedance(max_abs_w_e_, n, p * w_peak, dt_s_);
    if (q < 0.0 || w < 0.0) {
      return EventTime::Not(std::string(q < 0.0 ? "|q_e|" : "|w_e|") + " was still outside the " +
                            std::to_string(static_cast<int>(std::lround(p * 100.0))) +
                            " % band at the end of the run (t = " + std::to_string(m.simulated_s) +
                            " s)");
    }
    return EventTime::At(std::max(q, w));
  };
  m.settling_time_2pct_s = settle(0.02);
  m.settling_time_5pct_s = settle(0.05);
  const std::string no_command = "no controller command in the run";
  if (commanded_count_ == 0) {
    m.reaching_time_s = EventTime::Not(no_command);
    m.reaching_time_band_s = EventTime::Not(no_command);
  } else {
    const Eigen::Array3i never = (first_reach_s_.array() < 0.0).cast<int>();
    m.reaching_time_s =
        never.any() ? EventTime::Not("|S| never fell below 1e-3 on axis " + Axes(never))
                    : EventTime::At(first_reach_s_.maxCoeff());
    // Still outside the band at the last commanded step: it never entered it for good.
    const Eigen::Array3i outside =
        (last_band_exit_s_.array() > last_commanded_t_s_).cast<int>();
    m.reaching_time_band_s =
        outside.any() ? EventTime::Not("|S| was still above 1 % of |S(0)| at the last command "
                                       "on axis " + Axes(outside))
                      : EventTime::At(last_band_exit_s_.maxCoeff());
  }
  m.itae_rate = itae_rate_;
  m.effort = effort_;
  m.ise_rate = ise_rate_;
  m.itae_attitude = itae_attitude_;
  m.control_effort_n2m2s = effort_;
  m.cost_eq30 = weights_.itae_rate * itae_rate_ + weights_.effort * effort_ +
                weights_.ise_rate * ise_rate_ + weights_.itae_attitude * itae_attitude_;
  const double window_s =
      std::clamp(m.simulated_s, kChatterStart_s, kChatterEnd_s) - kChatterStart_s;
  m.chattering_per_s = window_s > 0.0 ? static_cast<double>(sign_changes_) / window_s : 0.0;
  const AttitudeError e = ComputeAttitudeError(final_state.q_IB(), final_state.w_IB_B(),
                                               scenario_.q_IR, scenario_.w_IR_B);
  m.final_attitude_error_deg = 2.0 * std::atan2(e.q_e.norm(), std::abs(e.q_e4)) * 180.0 / kPi;
  m.final_rate_error_radps = e.w_e_radps.norm();
  m.max_momentum_drift_nms = max_momentum_drift_;
  m.max_wheel_speed_radps = max_wheel_speed_;
  m.max_abs_sliding_variable_end = last_abs_s_.maxCoeff();
  return m;
}

nlohmann::json ToJson(const Metrics& m) {
  nlohmann::json values = {
      {"settling_time_2pct_s", Value(m.settling_time_2pct_s)},
      {"settling_time_5pct_s", Value(m.settling_time_5pct_s)},
      {"reaching_time_s", Value(m.reaching_time_s)},
      {"reaching_time_band_s", Value(m.reaching_time_band_s)},
      {"control_effort_n2m2s", m.control_effort_n2m2s},
      {"cost_eq30", m.cost_eq30},
      {"cost_terms", {{"itae_rate", m.itae_rate}, {"effort", m.effort},
                      {"ise_rate", m.ise_rate}, {"itae_attitude", m.itae_attitude}}},
      {"chattering_per_s", m.chattering_per_s},
      {"final_attitude_error_deg", m.final_attitude_error_deg},
      {"final_rate_error_radps", m.final_rate_error_radps},
      {"max_momentum_drift_nms", m.max_momentum_drift_nms},
      {"max_wheel_speed_radps", m.max_wheel_speed_radps},
      {"max_abs_sliding_variable_end", m.max_abs_sliding_variable_end},
      {"simulated_s", m.simulated_s},
      {"wall_time_s", m.wall_time_s}};
  nlohmann::json definitions = {
      {"settling_time_2pct_s", "last time any |q_e,i| > 0.02*max_i|q_e,i(0)| or any |w_e,i| > "
                               "0.02*max over t,i of |w_e,i| (truth, every plant step); null "
                               "if still outside at the last step"},
      {"settling_time_5pct_s", "as settling_time_2pct_s with 0.05"},
      {"reaching_time_s", "max over axes of the first time |S_i| < 1e-3, over the steps with a "
                          "command in force; null if an axis never reached it"},
      {"reaching_time_band_s", "max over axes of the last time |S_i| > 0.01*|S_i(0)|, S(0) the "
                               "first command's; null if still above at the last command"},
      {"control_effort_n2m2s", "sum over axes of the integral of T_w,i^2 dt, T_w the limited "
                               "wheel command held over each plant step [N^2 m^2 s]"},
      {"cost_eq30", "0.31*ITAE(w_e) + 0.15*int T_w^2 + 0.18*ISE(w_e) + 0.36*ITAE(q_e), each "
                    "summed over axes, left rectangle rule over the run"},
      {"chattering_per_s", "sign changes of T_w per second summed over axes over 30-60 s, "
                           "counting consecutive samples with |T_w| > 1e-3 N m"},
      {"final_attitude_error_deg", "rotation angle of q_RB at the end"},
      {"final_rate_error_radps", "|w_e| at the end"},
      {"max_momentum_drift_nms", "max over t of |R(q)(J0 w + h_w) - its initial value|, "
                                 "inertial frame; conserved without disturbance or inertia step"},
      {"max_wheel_speed_radps", "max |h_w,i| / rotor inertia"},
      {"wall_time_s", "wall-clock time of the run"}};
  nlohmann::json not_happened = nlohmann::json::object();
  const std::pair<const char*, const EventTime*> events[] = {
      {"settling_time_2pct_s", &m.settling_time_2pct_s},
      {"settling_time_5pct_s", &m.settling_time_5pct_s},
      {"reaching_time_s", &m.reaching_time_s},
      {"reaching_time_band_s", &m.reaching_time_band_s}};
  for (const auto& [key, event] : events) {
    if (!event->happened()) not_happened[key] = event->why_not;
  }
  return {{"values", values}, {"definitions", definitions}, {"not_happened", not_happened}};
}

}  // namespace adcs::plant
