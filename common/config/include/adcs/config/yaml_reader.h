#pragma once
/// @file
/// Reading configuration files once, at start-up, with errors a user can act on. Every error
/// names the file, the key (as a dotted path) and what was expected, e.g.
///   deploy/scenarios/x.yaml: key 'plant.step_s': expected a positive number, got '-0.001'

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <initializer_list>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace adcs::config {

/// A configuration file that cannot be used. what() is the full message.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A view of one YAML mapping inside a file, remembering where it is for error messages.
class YamlReader {
 public:
  /// Parses the file. Throws ConfigError if it cannot be read or is not a YAML mapping.
  static YamlReader Load(const std::string& path);

  /// Whether the key is present (and not null).
  bool Has(std::string_view key) const;

  /// A required sub-mapping.
  YamlReader Child(std::string_view key) const;
  /// A required sequence of mappings, each item's path being key[i].
  std::vector<YamlReader> Items(std::string_view key) const;

  /// Required scalars. Throw ConfigError when missing or of the wrong type.
  double Number(std::string_view key) const;
  double PositiveNumber(std::string_view key) const;
  double NonNegativeNumber(std::string_view key) const;
  /// A number in [lo, hi].
  double NumberIn(std::string_view key, double lo, double hi) const;
  int Integer(std::string_view key) const;
  bool Boolean(std::string_view key) const;
  std::string String(std::string_view key) const;
  /// A string that must be one of `choices`.
  std::string Choice(std::string_view key, std::initializer_list<std::string_view> choices) const;
  std::string Choice(std::string_view key, std::span<const std::string_view> choices) const;
  /// A sequence of exactly N numbers.
  Eigen::Vector3d Vector3(std::string_view key) const;
  Eigen::Vector4d Vector4(std::string_view key) const;

  /// Optional variants: the default when the key is absent, an error when present but wrong.
  double Number(std::string_view key, double fallback) const;
  double PositiveNumber(std::string_view key, double fallback) const;
  double NonNegativeNumber(std::string_view key, double fallback) const;
  bool Boolean(std::string_view key, bool fallback) const;
  std::string Choice(std::string_view key, std::initializer_list<std::string_view> choices,
                     std::string_view fallback) const;

  /// Refuses keys not in `known` (catches typos such as 'kp ' or 'step').
  void RejectUnknownKeys(std::initializer_list<std::string_view> known) const;
  void RejectUnknownKeys(std::span<const std::string_view> known) const;

  /// Throws ConfigError "<file>: key '<path.key>': <what>".
  [[noreturn]] void Fail(std::string_view key, std::string_view what) const;

  const std::string& file() const { return file_; }

 private:
  YamlReader(std::string file, std::string path, YAML::Node node);
  YAML::Node Get(std::string_view key) const;
  std::string KeyPath(std::string_view key) const;
  template <int N>
  Eigen::Matrix<double, N, 1> VectorN(std::string_view key) const;

  std::string file_;
  std::string path_;
  YAML::Node node_;
};

}  // namespace adcs::config
