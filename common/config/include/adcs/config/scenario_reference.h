#pragma once
/// @file
/// The `reference:` block of a scenario file, the one part of a scenario that the controller
/// needs (plant_sim reads and checks the whole file: adcs/plant/scenario.h).

#include <Eigen/Dense>

#include <string>
#include <string_view>

#include "adcs/common/quaternion.h"
#include "adcs/config/yaml_reader.h"

namespace adcs::config {

struct ScenarioReference {
  QuatXyzw q_IR{0.0, 0.0, 0.0, 1.0};               ///< desired attitude, scalar last
  Eigen::Vector3d w_IR_B{Eigen::Vector3d::Zero()}; ///< desired rate [rad/s]
};

/// A unit quaternion [x, y, z, w] (scalar last) at `key`; an error names the key otherwise.
QuatXyzw ReadUnitQuaternion(const YamlReader& r, std::string_view key);

/// The `reference:` block (q_IR, w_IR_B_radps) of the scenario read by `scenario`.
ScenarioReference ReadReference(const YamlReader& scenario);

/// Only the reference of the scenario file at `path`; its other keys are not read.
ScenarioReference LoadReference(const std::string& path);

}  // namespace adcs::config
