// Typed, validated reads of fields out of YAML maps, shared by every file loader (scenario,
// calibration). Every failure names the file and the field and is raised through the
// loader's own error type (ScenarioError, CalibrationError, ...), so each loader keeps
// its own exception while the reading rules stay in one place.
#pragma once

#include <yaml-cpp/yaml.h>

#include <functional>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

namespace mvpc::scenario {

// Shortest text that reads back as the same double (for messages).
std::string formatNumber(double v);

class YamlReader {
 public:
  // Must throw; (source, field, what) as the loaders' error types take them.
  using Raise = std::function<void(const std::string& source, const std::string& field,
                                   const std::string& what)>;

  YamlReader(std::string source, Raise raise);
  // A reader whose failures throw Error(source, field, what).
  template <class Error>
  static YamlReader throwing(std::string source) {
    return YamlReader(std::move(source), [](const std::string& s, const std::string& f,
                                            const std::string& w) { throw Error(s, f, w); });
  }

  [[noreturn]] void fail(const std::string& field, const std::string& what) const;

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  // The text of the file named by source(); field "(file)" when it cannot be opened.
  std::string readText() const;
  // Parses YAML text; field "(file)" when it is not valid YAML.
  YAML::Node parse(const std::string& yaml_text) const;
  // readText() then parse(), and a map at the top level is required.
  YAML::Node loadMap() const;

  // Refuses keys that are not in `allowed` (a typo must not silently become a default).
  void onlyKeys(const YAML::Node& map, const std::string& path,
                std::initializer_list<const char*> allowed) const;

  // parent[key] as a map; an absent optional section gives a null node.
  YAML::Node map(const YAML::Node& parent, const std::string& key, const std::string& path,
                 bool required) const;

  // Finite number; without a fallback the field is required.
  double number(const YAML::Node& parent, const std::string& key, const std::string& path,
                std::optional<double> fallback) const;
  double scalarNumber(const YAML::Node& node, const std::string& field) const;
  // A list of finite numbers, of exactly `count` entries when given.
  std::vector<double> numbers(const YAML::Node& parent, const std::string& key,
                              const std::string& path, std::optional<std::size_t> count) const;

  long long integer(const YAML::Node& parent, const std::string& key, const std::string& path,
                    std::optional<long long> fallback) const;
  long long scalarInteger(const YAML::Node& node, const std::string& field) const;

  bool boolean(const YAML::Node& parent, const std::string& key, const std::string& path,
               bool fallback) const;

  // Without a fallback the field is required.
  std::string string(const YAML::Node& parent, const std::string& key, const std::string& path,
                     const std::optional<std::string>& fallback) const;

  const std::string& source() const { return source_; }

 private:
  std::string source_;
  Raise raise_;
};

}  // namespace mvpc::scenario
