#include "adcs/config/scenario_reference.h"

#include <cmath>

namespace adcs::config {

QuatXyzw ReadUnitQuaternion(const YamlReader& r, std::string_view key) {
  constexpr double kUnitNormTol = 1e-6;
  const QuatXyzw q = r.Vector4(key);
  if (std::abs(q.norm() - 1.0) > kUnitNormTol) {
    r.Fail(key, "expected a unit quaternion [x, y, z, w] (scalar last), norm is " +
                    std::to_string(q.norm()));
  }
  return q;
}

ScenarioReference ReadReference(const YamlReader& scenario) {
  const YamlReader reference = scenario.Child("reference");
  reference.RejectUnknownKeys({"q_IR", "w_IR_B_radps"});
  return {ReadUnitQuaternion(reference, "q_IR"), reference.Vector3("w_IR_B_radps")};
}

ScenarioReference LoadReference(const std::string& path) {
  return ReadReference(YamlReader::Load(path));
}

}  // namespace adcs::config
