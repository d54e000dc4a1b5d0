#pragma once

// What a node's live reconfigurations (dynamic_reconfigure) did: each accepted request's
// changes as text ("deterministic true -> false"), the refused ones with their reason,
// for the node's log line and its diagnostics. The settings are name / value text pairs,
// values with their units, so that one record serves every node.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <diagnostic_updater/diagnostic_updater.h>

namespace cemrl_ros {

struct Setting {
  std::string name;
  std::string value;  // with its unit: "0.1 s", "20 Hz", "true", "noise"
};
using Settings = std::vector<Setting>;

// "%g" of x with a unit: "0.1 s", "20 Hz"; no unit: "5".
std::string formatValue(double x, const std::string& unit = "");

// The settings that differ, "name old -> new" joined by ", ", in `after`'s order; ""
// when none does. Both lists must name the same settings in the same order (else
// std::invalid_argument: a node's own bug, not a user's request).
std::string describeChanges(const Settings& before, const Settings& after);

class ReconfigureRecord {
 public:
  // An applied request: returns describeChanges(before, after) and, unless it is empty
  // (a request that changed nothing, as dynamic_reconfigure's first call at start),
  // counts it as the last change.
  std::string accepted(const Settings& before, const Settings& after);
  // A request refused with `reason`; the node kept its settings.
  void refused(std::string reason);

  uint64_t changes() const { return changes_; }
  uint64_t refusals() const { return refusals_; }
  const std::string& lastChange() const { return last_change_; }
  const std::string& lastRefusal() const { return last_refusal_; }

  // The current settings (one entry each), then "reconfigurations" (count), "last
  // reconfiguration", "reconfigurations refused" and "last refused reconfiguration".
  void addDiagnostics(diagnostic_updater::DiagnosticStatusWrapper& stat,
                      const Settings& current) const;

 private:
  uint64_t changes_ = 0, refusals_ = 0;
  std::string last_change_ = "(none)", last_refusal_ = "(none)";
};

}  // namespace cemrl_ros
