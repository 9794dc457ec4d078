#include "adcs/config/yaml_reader.h"

#include <cmath>
#include <filesystem>
#include <sstream>

namespace adcs::config {
namespace {

std::string Describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list of " + std::to_string(node.size());
  return "a mapping";
}

}  // namespace

YamlReader::YamlReader(std::string file, std::string path, YAML::Node node)
    : file_(std::move(file)), path_(std::move(path)), node_(std::move(node)) {}

YamlReader YamlReader::Load(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) {
    throw ConfigError(path + ": no such file");
  }
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": not valid YAML: " + e.what());
  }
  if (!root.IsMap()) throw ConfigError(path + ": expected a YAML mapping at the top level");
  return YamlReader(path, "", root);
}

std::string YamlReader::KeyPath(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

void YamlReader::Fail(std::string_view key, std::string_view what) const {
  throw ConfigError(file_ + ": key '" + KeyPath(key) + "': " + std::string(what));
}

YAML::Node YamlReader::Get(std::string_view key) const {
  const YAML::Node child = node_[std::string(key)];
  if (!child.IsDefined() || child.IsNull()) Fail(key, "missing");
  return child;
}

bool YamlReader::Has(std::string_view key) const {
  const YAML::Node child = node_[std::string(key)];
  return child.IsDefined() && !child.IsNull();
}

YamlReader YamlReader::Child(std::string_view key) const {
  const YAML::Node child = Get(key);
  if (!child.IsMap()) Fail(key, "expected a mapping, got " + Describe(child));
  return YamlReader(file_, KeyPath(key), child);
}

std::vector<YamlReader> YamlReader::Items(std::string_view key) const {
  const YAML::Node child = Get(key);
  if (!child.IsSequence()) Fail(key, "expected a sequence of mappings, got " + Describe(child));
  std::vector<YamlReader> items;
  for (std::size_t i = 0; i < child.size(); ++i) {
    const std::string item_key = std::string(key) + "[" + std::to_string(i) + "]";
    if (!child[i].IsMap()) Fail(item_key, "expected a mapping, got " + Describe(child[i]));
    items.push_back(YamlReader(file_, KeyPath(item_key), child[i]));
  }
  return items;
}

double YamlReader::Number(std::string_view key) const {
  const YAML::Node child = Get(key);
  double value = 0.0;
  if (!child.IsScalar() || !YAML::convert<double>::decode(child, value) || !std::isfinite(value)) {
    Fail(key, "expected a finite number, got " + Describe(child));
  }
  return value;
}

double YamlReader::PositiveNumber(std::string_view key) const {
  const double value = Number(key);
  if (!(value > 0.0)) Fail(key, "expected a positive number, got '" + Get(key).Scalar() + "'");
  return value;
}

double YamlReader::NonNegativeNumber(std::string_view key) const {
  const double value = Number(key);
  if (value < 0.0) Fail(key, "expected a number >= 0, got '" + Get(key).Scalar() + "'");
  return value;
}

double YamlReader::NumberIn(std::string_view key, double lo, double hi) const {
  const double value = Number(key);
  if (value < lo || value > hi) {
    std::ostringstream what;
    what << "expected a number in [" << lo << ", " << hi << "], got '" << Get(key).Scalar() << "'";
    Fail(key, what.str());
  }
  return value;
}

int YamlReader::Integer(std::string_view key) const {
  const YAML::Node child = Get(key);
  int value = 0;
  if (!child.IsScalar() || !YAML::convert<int>::decode(child, value)) {
    Fail(key, "expected an integer, got " + Describe(child));
  }
  return value;
}

bool YamlReader::Boolean(std::string_view key) const {
  const YAML::Node child = Get(key);
  bool value = false;
  if (!child.IsScalar() || !YAML::convert<bool>::decode(child, value)) {
    Fail(key, "expected true or false, got " + Describe(child));
  }
  return value;
}

std::string YamlReader::String(std::string_view key) const {
  const YAML::Node child = Get(key);
  if (!child.IsScalar()) Fail(key, "expected a string, got " + Describe(child));
  return child.Scalar();
}

std::string YamlReader::Choice(std::string_view key,
                               std::initializer_list<std::string_view> choices) const {
  return Choice(key, std::span<const std::string_view>(choices.begin(), choices.size()));
}

std::string YamlReader::Choice(std::string_view key,
                               std::span<const std::string_view> choices) const {
  const std::string value = String(key);
  std::string list;
  for (const std::string_view choice : choices) {
    if (value == choice) return value;
    list += (list.empty() ? "" : ", ") + std::string(choice);
  }
  Fail(key, "expected one of [" + list + "], got '" + value + "'");
}

template <int N>
Eigen::Matrix<double, N, 1> YamlReader::VectorN(std::string_view key) const {
  const YAML::Node child = Get(key);
  const std::string expected = "expected a list of " + std::to_string(N) + " numbers";
  if (!child.IsSequence() || child.size() != static_cast<std::size_t>(N)) {
    Fail(key, expected + ", got " + Describe(child));
  }
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) {
    double value = 0.0;
    if (!YAML::convert<double>::decode(child[static_cast<std::size_t>(i)], value) ||
        !std::isfinite(value)) {
      Fail(key, expected + ", element " + std::to_string(i) + " is " +
                    Describe(child[static_cast<std::size_t>(i)]));
    }
    v(i) = value;
  }
  return v;
}

Eigen::Vector3d YamlReader::Vector3(std::string_view key) const { return VectorN<3>(key); }
Eigen::Vector4d YamlReader::Vector4(std::string_view key) const { return VectorN<4>(key); }

double YamlReader::Number(std::string_view key, double fallback) const {
  return Has(key) ? Number(key) : fallback;
}
double YamlReader::PositiveNumber(std::string_view key, double fallback) const {
  return Has(key) ? PositiveNumber(key) : fallback;
}
double YamlReader::NonNegativeNumber(std::string_view key, double fallback) const {
  return Has(key) ? NonNegativeNumber(key) : fallback;
}
bool YamlReader::Boolean(std::string_view key, bool fallback) const {
  return Has(key) ? Boolean(key) : fallback;
}
std::string YamlReader::Choice(std::string_view key,
                               std::initializer_list<std::string_view> choices,
                               std::string_view fallback) const {
  return Has(key) ? Choice(key, choices) : std::string(fallback);
}

void YamlReader::RejectUnknownKeys(std::initializer_list<std::string_view> known) const {
  RejectUnknownKeys(std::span<const std::string_view>(known.begin(), known.size()));
}

void YamlReader::RejectUnknownKeys(std::span<const std::string_view> known) const {
  for (const auto& entry : node_) {
    const std::string key = entry.first.as<std::string>();
    bool found = false;
    std::string list;
    for (const std::string_view k : known) {
      found = found || key == k;
      list += (list.empty() ? "" : ", ") + std::string(k);
    }
    if (!found) Fail(key, "unknown key (known: " + list + ")");
  }
}

}  // namespace adcs::config
