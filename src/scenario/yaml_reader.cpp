#include "mvpc_testbed/scenario/yaml_reader.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace mvpc::scenario {

std::string formatNumber(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

YamlReader::YamlReader(std::string source, Raise raise)
    : source_(std::move(source)), raise_(std::move(raise)) {}

void YamlReader::fail(const std::string& field, const std::string& what) const {
  raise_(source_, field, what);
  throw std::logic_error("YamlReader: the raise callback returned instead of throwing");
}

std::string YamlReader::readText() const {
  std::ifstream file(source_);
  if (!file) fail("(file)", "cannot be opened");
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

YAML::Node YamlReader::parse(const std::string& yaml_text) const {
  try {
    return YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    fail("(file)", "not valid YAML: " + e.msg + " at line " + std::to_string(e.mark.line + 1));
  }
}

YAML::Node YamlReader::loadMap() const {
  const YAML::Node root = parse(readText());
  if (!root.IsMap()) fail("(file)", "expected a YAML map at the top level");
  return root;
}

void YamlReader::onlyKeys(const YAML::Node& map, const std::string& path,
                          std::initializer_list<const char*> allowed) const {
  for (const auto& kv : map) {
    // A complex key (`? [a, b]`) has no name to check; as<std::string> would throw yaml-cpp's
    // own exception past the loader (fuzz_scenario_loader).
    if (!kv.first.IsScalar())
      fail(path.empty() ? "(file)" : path, "a key must be a plain name, not a list or a map");
    const std::string key = kv.first.as<std::string>();
    if (std::none_of(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; })) {
      std::string list;
      for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
      fail(join(path, key), "unknown field (expected one of: " + list + ")");
    }
  }
}

YAML::Node YamlReader::map(const YAML::Node& parent, const std::string& key,
                           const std::string& path, bool required) const {
  const YAML::Node node = parent[key];
  if (!node) {
    if (required) fail(join(path, key), "missing (required section)");
    return node;
  }
  if (!node.IsMap()) fail(join(path, key), "expected a map of fields");
  return node;
}

double YamlReader::number(const YAML::Node& parent, const std::string& key, const std::string& path,
                          std::optional<double> fallback) const {
  const YAML::Node node = parent[key];
  const std::string field = join(path, key);
  if (!node) {
    if (!fallback) fail(field, "missing (required number)");
    return *fallback;
  }
  return scalarNumber(node, field);
}

double YamlReader::scalarNumber(const YAML::Node& node, const std::string& field) const {
  if (!node.IsScalar()) fail(field, "expected a number");
  double v = 0.0;
  try {
    v = node.as<double>();
  } catch (const YAML::Exception&) {
    fail(field, "expected a number, got '" + node.Scalar() + "'");
  }
  if (!std::isfinite(v)) fail(field, "must be finite, got " + node.Scalar());
  return v;
}

std::vector<double> YamlReader::numbers(const YAML::Node& parent, const std::string& key,
                                        const std::string& path,
                                        std::optional<std::size_t> count) const {
  const YAML::Node node = parent[key];
  const std::string field = join(path, key);
  const std::string expected =
      count ? "a list of " + std::to_string(*count) + " numbers" : std::string("a list of numbers");
  if (!node) fail(field, "missing (required " + expected + ")");
  if (!node.IsSequence()) fail(field, "expected " + expected);
  if (count && node.size() != *count) {
    fail(field, "expected " + expected + ", got " + std::to_string(node.size()));
  }
  std::vector<double> values;
  for (std::size_t i = 0; i < node.size(); ++i) {
    values.push_back(scalarNumber(node[i], field + "[" + std::to_string(i) + "]"));
  }
  return values;
}

long long YamlReader::integer(const YAML::Node& parent, const std::string& key,
                              const std::string& path, std::optional<long long> fallback) const {
  const YAML::Node node = parent[key];
  const std::string field = join(path, key);
  if (!node) {
    if (!fallback) fail(field, "missing (required integer)");
    return *fallback;
  }
  return scalarInteger(node, field);
}

long long YamlReader::scalarInteger(const YAML::Node& node, const std::string& field) const {
  if (!node.IsScalar()) fail(field, "expected an integer");
  try {
    return node.as<long long>();
  } catch (const YAML::Exception&) {
    fail(field, "expected an integer, got '" + node.Scalar() + "'");
  }
}

bool YamlReader::boolean(const YAML::Node& parent, const std::string& key, const std::string& path,
                         bool fallback) const {
  const YAML::Node node = parent[key];
  if (!node) return fallback;
  if (!node.IsScalar()) fail(join(path, key), "expected true or false");
  try {
    return node.as<bool>();
  } catch (const YAML::Exception&) {
    fail(join(path, key), "expected true or false, got '" + node.Scalar() + "'");
  }
}

std::string YamlReader::string(const YAML::Node& parent, const std::string& key,
                               const std::string& path,
                               const std::optional<std::string>& fallback) const {
  const YAML::Node node = parent[key];
  if (!node) {
    if (!fallback) fail(join(path, key), "missing (required string)");
    return *fallback;
  }
  if (!node.IsScalar()) fail(join(path, key), "expected a string");
  return node.Scalar();
}

}  // namespace mvpc::scenario
