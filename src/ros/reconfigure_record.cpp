#include "cemrl_ros/reconfigure_record.h"

#include <cstdio>
#include <stdexcept>

namespace cemrl_ros {

std::string formatValue(double x, const std::string& unit) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", x);
  return unit.empty() ? std::string(buffer) : std::string(buffer) + " " + unit;
}

std::string describeChanges(const Settings& before, const Settings& after) {
  if (before.size() != after.size()) {
    throw std::invalid_argument("describeChanges: " + std::to_string(before.size()) +
                                " settings before, " + std::to_string(after.size()) + " after");
  }
  std::string text;
  for (size_t i = 0; i < after.size(); ++i) {
    if (before[i].name != after[i].name) {
      throw std::invalid_argument("describeChanges: setting " + std::to_string(i) + " is '" +
                                  before[i].name + "' before and '" + after[i].name + "' after");
    }
    if (before[i].value == after[i].value) continue;
    text += (text.empty() ? "" : ", ") + after[i].name + " " + before[i].value + " -> " +
            after[i].value;
  }
  return text;
}

std::string ReconfigureRecord::accepted(const Settings& before, const Settings& after) {
  std::string change = describeChanges(before, after);
  if (!change.empty()) {
    ++changes_;
    last_change_ = change;
  }
  return change;
}

void ReconfigureRecord::refused(std::string reason) {
  ++refusals_;
  last_refusal_ = std::move(reason);
}

void ReconfigureRecord::addDiagnostics(diagnostic_updater::DiagnosticStatusWrapper& stat,
                                       const Settings& current) const {
  for (const Setting& s : current) stat.add(s.name, s.value);
  stat.add("reconfigurations", changes_);
  stat.add("last reconfiguration", last_change_);
  stat.add("reconfigurations refused", refusals_);
  stat.add("last refused reconfiguration", last_refusal_);
}

}  // namespace cemrl_ros
