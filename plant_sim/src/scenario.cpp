#include "adcs/plant/scenario.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "adcs/common/control_rate.h"
#include "adcs/config/scenario_reference.h"
#include "adcs/config/yaml_reader.h"

namespace adcs::plant {
namespace {

using config::ReadUnitQuaternion;
using config::YamlReader;

constexpr double kMaxInertia_kgm2 = 1e6;
constexpr double kMaxWheelTorque_nm = 100.0;
constexpr double kMaxPlantStep_s = 0.1;

PlantParams ReadPlant(const YamlReader& r) {
  r.RejectUnknownKeys({"inertia_kgm2", "wheel_time_constant_s", "wheel_torque_limit_nm",
                       "wheel_rotor_inertia_kgm2"});
  PlantParams p;
  const Eigen::Vector3d J = r.Vector3("inertia_kgm2");
  if ((J.array() <= 0.0).any() || (J.array() > kMaxInertia_kgm2).any()) {
    r.Fail("inertia_kgm2", "expected three numbers in (0, 1e6] kg m^2 (1e6: far above any "
                           "satellite; more is a unit slip)");
  }
  p.J0_B = J.asDiagonal();
  p.wheel_time_constant_s = r.PositiveNumber("wheel_time_constant_s");
  p.wheel_torque_limit_nm = r.PositiveNumber("wheel_torque_limit_nm");
  if (p.wheel_torque_limit_nm > kMaxWheelTorque_nm) {
    r.Fail("wheel_torque_limit_nm", "expected at most 100 N m (reaction wheels give mN m to a "
                                    "few N m; more is a unit slip)");
  }
  p.wheel_rotor_inertia_kgm2 = r.PositiveNumber("wheel_rotor_inertia_kgm2");
  return p;
}

DisturbanceConfig ReadDisturbance(const YamlReader& r, double plant_step_s, double duration_s) {
  r.RejectUnknownKeys({"enabled", "start_s", "end_s", "bound_nm", "hold_period_s", "seed"});
  DisturbanceConfig d;
  d.enabled = r.Boolean("enabled");
  d.start_s = r.NonNegativeNumber("start_s", d.start_s);
  d.end_s = r.NonNegativeNumber("end_s", d.end_s);
  if (d.end_s < d.start_s) r.Fail("end_s", "expected end_s >= start_s");
  if (d.enabled && d.start_s >= duration_s) {
    r.Fail("start_s", "expected a time before the end of the run (duration_s " +
                          std::to_string(duration_s) + " s)");
  }
  if (d.enabled && d.end_s > duration_s) {
    r.Fail("end_s", "expected a time within the run (duration_s " + std::to_string(duration_s) +
                        " s)");
  }
  d.bound_nm = r.Has("bound_nm") ? r.Vector3("bound_nm") : d.bound_nm;
  if ((d.bound_nm.array() < 0.0).any()) r.Fail("bound_nm", "expected three numbers >= 0");
  d.hold_period_s = r.PositiveNumber("hold_period_s", plant_step_s);
  d.seed = static_cast<std::uint64_t>(r.Has("seed") ? r.Integer("seed") : 1);
  return d;
}

std::vector<SensorFault> ReadSensorFaults(const YamlReader& r, double duration_s) {
  std::vector<SensorFault> faults;
  for (const YamlReader& item : r.Items("sensor_faults")) {
    item.RejectUnknownKeys({"kind", "channel", "start_s", "duration_s", "value"});
    SensorFault f;
    const std::string kind = item.Choice("kind", {"nan", "frozen", "spike", "bias", "dropout"});
    f.kind = kind == "nan"      ? SensorFaultKind::kNan
             : kind == "frozen" ? SensorFaultKind::kFrozen
             : kind == "spike"  ? SensorFaultKind::kSpike
             : kind == "bias"   ? SensorFaultKind::kBias
                                : SensorFaultKind::kDropout;
    f.channel = item.Choice("channel", {"attitude", "body_rate"}) == "attitude"
                    ? SensorChannel::kAttitude
                    : SensorChannel::kBodyRate;
    f.start_s = item.NonNegativeNumber("start_s");
    if (f.start_s >= duration_s) {
      item.Fail("start_s", "expected a time before the end of the run (duration_s " +
                               std::to_string(duration_s) + " s)");
    }
    f.duration_s = item.PositiveNumber("duration_s");
    const bool needs_value = f.kind == SensorFaultKind::kSpike || f.kind == SensorFaultKind::kBias;
    if (needs_value) {
      f.value_B = item.Vector3("value");
    } else if (item.Has("value")) {
      item.Fail("value", "only spike and bias take a value");
    }
    faults.push_back(f);
  }
  return faults;
}

bool IsWholeMultiple(double value, double unit) {
  const double ratio = value / unit;
  return ratio >= 1.0 - 1e-9 && std::abs(ratio - std::round(ratio)) < 1e-6;
}

}  // namespace

int Scenario::StepsPerControlPeriod() const {
  return static_cast<int>(std::lround(control_period_s / plant_step_s));
}

long Scenario::ControlPeriods() const { return std::lround(duration_s / control_period_s); }

void Scenario::SetControlRate(double rate_hz) {
  const double period_s = ControlPeriodS(rate_hz);
  const std::string rate = fmt::format("--rate-hz {:g} (control period {:g} s)", rate_hz, period_s);
  if (control_period_from_file && std::abs(period_s - control_period_s) > 1e-12 * period_s) {
    throw config::ConfigError(fmt::format(
        "{}: key 'control_period_s': {:g} s ({:g} Hz) disagrees with {}; one scenario file is "
        "one run: remove the key to run at the tool's rate, or give the matching --rate-hz",
        file, control_period_s, 1.0 / control_period_s, rate));
  }
  if (!IsWholeMultiple(period_s, plant_step_s)) {
    throw config::ConfigError(fmt::format("{}: key 'plant_step_s': {} is not a whole number of "
                                          "plant steps of {:g} s", file, rate, plant_step_s));
  }
  if (!IsWholeMultiple(duration_s, period_s)) {
    throw config::ConfigError(fmt::format("{}: key 'duration_s': {:g} s is not a whole number of "
                                          "control periods at {}", file, duration_s, rate));
  }
  control_period_s = period_s;
}

Scenario LoadScenario(const std::string& path) {
  const YamlReader r = YamlReader::Load(path);
  r.RejectUnknownKeys({"name", "duration_s", "plant_step_s", "control_period_s",
                       "renormalize_quaternion", "plant", "initial", "reference", "disturbance",
                       "inertia_step", "sensor_faults"});
  Scenario s;
  s.file = path;
  s.name = r.String("name");
  s.duration_s = r.PositiveNumber("duration_s");
  s.plant_step_s = r.PositiveNumber("plant_step_s");
  if (s.plant_step_s > kMaxPlantStep_s) {
    r.Fail("plant_step_s", "expected at most 0.1 s");
  }
  // The controller's period: stated, or the tool's rate (SetControlRate), one plant step until
  // then (the paper's continuous law).
  s.control_period_from_file = r.Has("control_period_s");
  s.control_period_s =
      s.control_period_from_file ? r.PositiveNumber("control_period_s") : s.plant_step_s;
  if (!IsWholeMultiple(s.control_period_s, s.plant_step_s)) {
    r.Fail("control_period_s", "expected a whole multiple of plant_step_s");
  }
  if (!IsWholeMultiple(s.duration_s, s.control_period_s)) {
    r.Fail("duration_s", "expected a whole multiple of control_period_s");
  }
  s.renormalize_quaternion = r.Boolean("renormalize_quaternion", true);
  s.plant = ReadPlant(r.Child("plant"));
  if (s.plant_step_s > s.plant.wheel_time_constant_s) {
    r.Fail("plant_step_s", "expected at most plant.wheel_time_constant_s (" +
                               std::to_string(s.plant.wheel_time_constant_s) +
                               " s): RK4 has to resolve the wheel lag");
  }

  const YamlReader initial = r.Child("initial");
  initial.RejectUnknownKeys({"q_IB", "w_IB_B_radps", "h_w_B_nms"});
  s.initial = PlantState(initial.Vector3("w_IB_B_radps"), ReadUnitQuaternion(initial, "q_IB"),
                         initial.Has("h_w_B_nms") ? initial.Vector3("h_w_B_nms")
                                                  : Eigen::Vector3d::Zero(),
                         Eigen::Vector3d::Zero());

  const config::ScenarioReference reference = config::ReadReference(r);
  s.q_IR = reference.q_IR;
  s.w_IR_B = reference.w_IR_B;

  if (r.Has("disturbance")) {
    s.disturbance = ReadDisturbance(r.Child("disturbance"), s.plant_step_s, s.duration_s);
  }
  if (r.Has("inertia_step")) {
    const YamlReader step = r.Child("inertia_step");
    step.RejectUnknownKeys({"delta", "time_s"});
    s.inertia_step.delta = step.NumberIn("delta", -0.9, 10.0);
    s.inertia_step.time_s = step.NonNegativeNumber("time_s");
    if (s.inertia_step.delta != 0.0 && s.inertia_step.time_s >= s.duration_s) {
      step.Fail("time_s", "expected a time before the end of the run (duration_s " +
                              std::to_string(s.duration_s) + " s)");
    }
  }
  if (r.Has("sensor_faults")) s.sensor_faults = ReadSensorFaults(r, s.duration_s);
  return s;
}

}  // namespace adcs::plant
