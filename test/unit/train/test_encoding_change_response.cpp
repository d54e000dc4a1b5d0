// scripts/plot_encoding.py's change response on hand-made traces: how many ticks the
// belief needs to reach its new level after a change, per direction, and how long z
// leaves the scale of the goals on the way; changes too short to settle are skipped.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cemrl/env/env_config.h"
#include "run_command.h"

namespace cemrl {
namespace {

struct Tick {
  int episode;
  double task, z;
  int cls;
};

// `count` ticks of one task: `lead` ticks at z `z0`, then z `z1`.
void segment(std::vector<Tick>& t, int episode, double task, int count, int lead, double z0,
             double z1, int cls0 = 0, int cls1 = 0) {
  for (int i = 0; i < count; ++i)
    t.push_back({episode, task, i < lead ? z0 : z1, i < lead ? cls0 : cls1});
}

std::string plotEncoding(const std::vector<Tick>& ticks, bool twoClasses, int& status) {
  const std::string dir = testing::TempDir() + "cemrl_change_response";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream csv(dir + "/trace.csv");
  csv << "episode,task_param,most_likely_class,z0,z0_var,p0" << (twoClasses ? ",p1" : "") << "\n";
  for (const Tick& t : ticks) {
    csv << t.episode << "," << t.task << "," << t.cls << "," << t.z << ",0.01,"
        << (t.cls == 0 ? 1 : 0) << (twoClasses ? (t.cls == 1 ? ",1" : ",0") : "") << "\n";
  }
  csv.close();
  return runCommand("/usr/bin/python3 " + packageDir() + "/scripts/plot_encoding.py " + dir +
                        "/trace.csv --out-prefix " + dir + "/trace 2>&1",
                    status);
}

bool has(const std::string& out, const std::string& line) {
  return out.find(line + "\n") != std::string::npos;
}

TEST(EncodingChangeResponse, CountsTicksToTheNewLevelAndOffTheScalePerDirection) {
  // Goals 0.5, 1 and 2 settle at z 1, 0.5 and -0.5: the scale is [-0.5, 1].
  std::vector<Tick> t;
  segment(t, 0, 1.0, 60, 0, 0.5, 0.5);
  segment(t, 0, 2.0, 60, 3, -3.0, -0.5);  // up: 3 ticks far past the fastest goal's z
  segment(t, 0, 0.5, 60, 5, 0.5, 1.0);    // down: 5 ticks inside the scale, off level
  segment(t, 1, 2.0, 60, 0, -0.5, -0.5);  // an episode start is no change
  segment(t, 1, 1.0, 10, 0, 0.5, 0.5);    // shorter than --settle 20: skipped
  segment(t, 1, 0.5, 60, 0, 1.0, 1.0);    // down: at its level at once
  int status = 0;
  const std::string out = plotEncoding(t, false, status);
  ASSERT_EQ(status, 0) << out;
  for (const char* line :
       {"changes_up 1", "changes_up_level_ticks_median 3", "changes_up_level_ticks_max 3",
        "changes_up_level_never 0", "changes_up_off_scale_share 1.000",
        "changes_up_off_scale_ticks_median 3", "changes_up_off_scale_ticks_max 3",
        "changes_down 2", "changes_down_level_ticks_median 2.5",
        "changes_down_level_ticks_max 5", "changes_down_level_never 0",
        "changes_down_off_scale_share 0.000", "changes_down_off_scale_ticks_max 0"}) {
    EXPECT_TRUE(has(out, line)) << line << "\n" << out;
  }
}

TEST(EncodingChangeResponse, WithSeveralClassesCountsTicksToTheSettledClass) {
  // Direction flips: class 1 forward, class 0 backward; z0 belongs to either class, so
  // no scale is reported.
  std::vector<Tick> t;
  segment(t, 0, 1.0, 60, 0, 0.8, 0.8, 1, 1);
  segment(t, 0, -1.0, 60, 4, 0.8, -0.8, 1, 0);
  segment(t, 0, 1.0, 60, 2, -0.8, 0.8, 0, 1);
  int status = 0;
  const std::string out = plotEncoding(t, true, status);
  ASSERT_EQ(status, 0) << out;
  for (const char* line : {"changes_up 1", "changes_up_level_ticks_max 2", "changes_down 1",
                           "changes_down_level_ticks_max 4", "changes_down_level_never 0"}) {
    EXPECT_TRUE(has(out, line)) << line << "\n" << out;
  }
  EXPECT_EQ(out.find("off_scale"), std::string::npos) << out;
}

TEST(EncodingChangeResponse, ATraceWithoutChangesReportsNone) {
  std::vector<Tick> t;
  segment(t, 0, 1.0, 60, 0, 0.5, 0.5);
  segment(t, 1, 2.0, 60, 0, -0.5, -0.5);
  int status = 0;
  const std::string out = plotEncoding(t, false, status);
  ASSERT_EQ(status, 0) << out;
  EXPECT_NE(out.find("spearman_rho "), std::string::npos) << out;
  EXPECT_EQ(out.find("changes_"), std::string::npos) << out;
}

}  // namespace
}  // namespace cemrl
