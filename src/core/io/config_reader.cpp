#include "cemrl/io/config_reader.h"

#include <fstream>

namespace cemrl {

YAML::Node loadYamlFile(const std::string& path) {
  std::ifstream probe(path);
  if (!probe) throw std::runtime_error("cannot open config file '" + path + "'");
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error("config file '" + path + "': " + e.what());
  }
}

ConfigReader::ConfigReader(const YAML::Node& node, std::string where)
    : node_(node), where_(std::move(where)) {
  if (node_ && !node_.IsNull() && !node_.IsMap()) {
    throw std::invalid_argument("config " + where_ + " must be a mapping");
  }
}

YAML::Node ConfigReader::child(const std::string& key) {
  used_.insert(key);
  return node_[key];
}

void ConfigReader::finish() const {
  if (!node_ || node_.IsNull()) return;
  std::string unknown;
  for (const auto& item : node_) {
    const auto key = item.first.as<std::string>();
    if (!used_.count(key)) unknown += (unknown.empty() ? "" : ", ") + key;
  }
  if (!unknown.empty()) {
    throw std::invalid_argument("config " + where_ + ": unknown key(s) " + unknown);
  }
}

}  // namespace cemrl
