#pragma once

#include <set>
#include <stdexcept>
#include <string>

#include <yaml-cpp/yaml.h>

namespace cemrl {

// Loads a YAML file; throws std::runtime_error naming the file on a missing file or a
// syntax error.
YAML::Node loadYamlFile(const std::string& path);

// Reads one YAML mapping key by key and rejects keys nobody asked for, so that a typo in
// a config file is an error instead of a silently ignored setting.
class ConfigReader {
 public:
  // `where` names the mapping in error messages (e.g. "env.trigger").
  ConfigReader(const YAML::Node& node, std::string where);

  template <typename T>
  T get(const std::string& key, const T& fallback) {
    used_.insert(key);
    const YAML::Node value = node_[key];
    if (!value || value.IsNull()) return fallback;
    try {
      return value.as<T>();
    } catch (const YAML::Exception&) {
      throw std::invalid_argument("config " + where_ + "." + key + ": cannot read '" +
                                  YAML::Dump(value) + "'");
    }
  }
  YAML::Node child(const std::string& key);
  // Throws std::invalid_argument listing every key that was never read.
  void finish() const;

 private:
  YAML::Node node_;
  std::string where_;
  std::set<std::string> used_;
};

}  // namespace cemrl
