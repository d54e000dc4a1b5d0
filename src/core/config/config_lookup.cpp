#include "cemrl/config/config_lookup.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "cemrl/env/env_config.h"

namespace cemrl {

namespace fs = std::filesystem;

std::vector<std::string> shippedConfigNames() {
  std::vector<std::string> names;
  const fs::path dir = fs::path(packageDir()) / "config";
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (entry.path().extension() == ".yaml") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string configPath(const std::string& name_or_path) {
  if (fs::is_regular_file(name_or_path)) return name_or_path;
  const bool is_name = !name_or_path.empty() &&
                       name_or_path.find('/') == std::string::npos &&
                       fs::path(name_or_path).extension().empty();
  if (is_name) {
    const fs::path shipped = fs::path(packageDir()) / "config" / (name_or_path + ".yaml");
    if (fs::is_regular_file(shipped)) return shipped.string();
  }
  std::string known;
  for (const std::string& name : shippedConfigNames()) known += (known.empty() ? "" : ", ") + name;
  throw std::invalid_argument("no config file '" + name_or_path + "'" +
                              (is_name ? " and no shipped config of that name" : "") +
                              " (shipped configs in " + packageDir() + "/config: " +
                              (known.empty() ? "none found" : known) + ")");
}

}  // namespace cemrl
