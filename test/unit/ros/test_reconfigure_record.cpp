// The nodes' record of live reconfigurations (reconfigure_record.h): the change text of
// a request, what counts as a change, refusals, and what goes into the diagnostics.
#include <map>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "cemrl_ros/reconfigure_record.h"

namespace {

using cemrl_ros::ReconfigureRecord;
using cemrl_ros::Settings;

TEST(ReconfigureRecord, FormatsValuesWithTheirUnits) {
  EXPECT_EQ(cemrl_ros::formatValue(0.1, "s"), "0.1 s");
  EXPECT_EQ(cemrl_ros::formatValue(20.0, "Hz"), "20 Hz");
  EXPECT_EQ(cemrl_ros::formatValue(5.0), "5");
}

TEST(ReconfigureRecord, DescribesOnlyWhatChanged) {
  const Settings before{{"deterministic", "true"}, {"belief_timeout", "0.1 s"}, {"ablation", "none"}};
  Settings after = before;
  EXPECT_EQ(cemrl_ros::describeChanges(before, after), "");
  after[0].value = "false";
  after[2].value = "noise";
  EXPECT_EQ(cemrl_ros::describeChanges(before, after),
            "deterministic true -> false, ablation none -> noise");
}

TEST(ReconfigureRecord, RefusesListsThatDoNotMatch) {
  const Settings two{{"rate", "20 Hz"}, {"action_timeout", "0.5 s"}};
  EXPECT_THROW(cemrl_ros::describeChanges(two, Settings{{"rate", "20 Hz"}}),
               std::invalid_argument);
  EXPECT_THROW(cemrl_ros::describeChanges(two, Settings{{"rate", "20 Hz"}, {"trigger", "time"}}),
               std::invalid_argument);
}

TEST(ReconfigureRecord, CountsChangesAndRefusalsButNotEmptyRequests) {
  ReconfigureRecord record;
  const Settings a{{"frequency", "4 Hz"}};
  const Settings b{{"frequency", "2 Hz"}};
  EXPECT_EQ(record.accepted(a, a), "");
  EXPECT_EQ(record.changes(), 0u) << "dynamic_reconfigure's first call changes nothing";
  EXPECT_EQ(record.lastChange(), "(none)");
  EXPECT_EQ(record.accepted(a, b), "frequency 4 Hz -> 2 Hz");
  EXPECT_EQ(record.changes(), 1u);
  EXPECT_EQ(record.lastChange(), "frequency 4 Hz -> 2 Hz");
  record.refused("amplitude must be in [0, 1]");
  EXPECT_EQ(record.refusals(), 1u);
  EXPECT_EQ(record.lastRefusal(), "amplitude must be in [0, 1]");
  EXPECT_EQ(record.lastChange(), "frequency 4 Hz -> 2 Hz") << "a refusal changes nothing";

  diagnostic_updater::DiagnosticStatusWrapper stat;
  record.addDiagnostics(stat, b);
  std::map<std::string, std::string> values;
  for (const auto& kv : stat.values) values[kv.key] = kv.value;
  EXPECT_EQ(values["frequency"], "2 Hz");
  EXPECT_EQ(values["reconfigurations"], "1");
  EXPECT_EQ(values["last reconfiguration"], "frequency 4 Hz -> 2 Hz");
  EXPECT_EQ(values["reconfigurations refused"], "1");
  EXPECT_EQ(values["last refused reconfiguration"], "amplitude must be in [0, 1]");
}

}  // namespace
