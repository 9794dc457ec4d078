#pragma once
/// @file
/// The Fast DDS XML profile file: the single place where QoS lives (deploy/qos/adcs_qos.xml).

#include <cstdint>
#include <span>
#include <string>

namespace adcs::dds {

/// The environment variable that names the profile file when no option is given.
inline constexpr const char* kQosEnvVar = "ADCS_QOS_PROFILE";

/// The profile file to load: `option` when not empty; else $ADCS_QOS_PROFILE when set; else
/// deploy/qos/adcs_qos.xml found by walking up from the executable's folder (build/<preset>/bin
/// sits three levels below the repository). Throws std::runtime_error when none is found.
std::string ResolveQosFile(const std::string& option);

/// Loads the profiles of `path` into Fast DDS (once per path per process). Throws
/// std::runtime_error "QoS profile file '<path>' does not exist" or "... could not be parsed".
void LoadQosFile(const std::string& path);

/// Checks that the deadline of each named data_writer/data_reader profile of the loaded file
/// `path` is at least two control periods; a profile without a deadline passes. Throws
/// std::runtime_error "<path>: profile '<name>': deadline 15 ms is less than two control
/// periods (2 x 10 ms)", or "... not found", naming the first that fails.
void CheckDeadlines(const std::string& path, std::span<const char* const> profiles,
                    std::int64_t control_period_ns);

}  // namespace adcs::dds
