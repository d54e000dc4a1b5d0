// scripts/diagnose_holds.py on hand-made traces: which segments a velocity model does
// not hold, and whether its belief sits at the goal, at the robot's own speed, at the
// goal's mirror about that speed, or elsewhere; short segments and other task families
// are left out, and traces it cannot read are refused with a message.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cemrl/env/env_config.h"
#include "run_command.h"

namespace cemrl {
namespace {

struct Tick {
  int episode, step;
  double goal, velocity, z;
  std::string family;
};

// `count` ticks of one goal at a steady velocity and belief z.
void segment(std::vector<Tick>& t, int episode, double goal, int count, double velocity,
             double z, const std::string& family = "goal_velocity") {
  int step = t.empty() || t.back().episode != episode ? 1 : t.back().step + 1;
  for (int i = 0; i < count; ++i) t.push_back({episode, step++, goal, velocity, z, family});
}

std::string diagnose(const std::vector<Tick>& ticks, const std::string& header, int& status,
                     std::string* path = nullptr) {
  const std::string dir = testing::TempDir() + "cemrl_diagnose_holds";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string file = dir + "/trace.csv";
  std::ofstream csv(file);
  csv << header << "\n";
  for (const Tick& t : ticks) {
    csv << t.episode << "," << t.step << "," << t.goal << "," << t.velocity << "," << t.z
        << ",0.01,1," << t.family;
    // Any column past the usual ones (p1) gets a 0.
    for (std::size_t c = std::count(header.begin(), header.end(), ','); c > 7; --c) csv << ",0";
    csv << "\n";
  }
  csv.close();
  if (path) *path = file;
  return runCommand("/usr/bin/python3 " + packageDir() + "/scripts/diagnose_holds.py " + file +
                        " 2>&1",
                    status);
}

const char* const kHeader = "episode,step,task_param,forward_velocity,z0,z0_var,p0,task_family";

bool has(const std::string& out, const std::string& line) {
  return out.find(line + "\n") != std::string::npos;
}

TEST(DiagnoseHolds, NamesWhereTheBeliefIsInEachSegmentTheRobotDoesNotHold) {
  // Held goals 1 and 2 m/s at z -1 and -2: the belief reads z -1.6 as 1.6 m/s.
  std::vector<Tick> t;
  segment(t, 0, 1.0, 100, 1.0, -1.0);
  segment(t, 0, 2.0, 100, 2.0, -2.0);
  segment(t, 0, 1.0, 100, 1.3, -1.6);  // above the goal, belief at its mirror 2 * 1.3 - 1
  segment(t, 1, 2.0, 100, 1.5, -2.0);  // the belief is right, the robot is slow
  segment(t, 1, 1.0, 100, 1.3, -2.0);  // 2 m/s: 0.4 from the mirror, 0.7 from the robot
  segment(t, 1, 2.0, 100, 1.6, -1.6);  // the belief at the robot's own speed
  segment(t, 1, 1.0, 30, 1.6, -1.6);   // no ticks past the settling time: left out
  segment(t, 2, 2.0, 100, 1.9, -2.0);  // 0.1 m/s short: held
  segment(t, 2, 2.0, 100, 0.0, 0.0, "rollover");  // no velocity goal: left out
  int status = 0;
  std::string path;
  const std::string out = diagnose(t, kHeader, status, &path);
  ASSERT_EQ(status, 0) << out;
  for (const std::string& line : std::vector<std::string>
       {"segments 7", "belief_map_goals 2", "belief_map_rho -1.0000", "unheld_segments 4",
        "unheld_belief_at_goal 1", "unheld_belief_at_robot 1", "unheld_belief_at_mirror 1",
        "unheld_belief_elsewhere 1",
        "unheld " + path + " episode 0 tick 201 goal 1.00 from 2.00 velocity 1.30 belief 1.60 "
                           "cause belief_at_mirror",
        "unheld " + path + " episode 1 tick 1 goal 2.00 from start velocity 1.50 belief 2.00 "
                           "cause belief_at_goal",
        "unheld " + path + " episode 1 tick 101 goal 1.00 from 2.00 velocity 1.30 belief 2.00 "
                           "cause belief_elsewhere",
        "unheld " + path + " episode 1 tick 201 goal 2.00 from 1.00 velocity 1.60 belief 1.60 "
                           "cause belief_at_robot"}) {
    EXPECT_TRUE(has(out, line)) << line << "\n" << out;
  }
}

TEST(DiagnoseHolds, RefusesTracesItCannotReadAsOneGoal) {
  std::vector<Tick> t;
  segment(t, 0, 1.0, 100, 1.0, -1.0);
  segment(t, 0, 2.0, 100, 2.0, -2.0);
  int status = 0;
  std::string out = diagnose(t, std::string(kHeader) + ",p1", status);
  EXPECT_NE(status, 0) << out;
  EXPECT_NE(out.find("several encoder classes"), std::string::npos) << out;

  out = diagnose(t, "episode,step,task_param,speed,z0,z0_var,p0,task_family", status);
  EXPECT_NE(status, 0) << out;
  EXPECT_NE(out.find("missing column(s) forward_velocity"), std::string::npos) << out;

  // One goal only: nothing to read a belief against.
  t.resize(100);
  out = diagnose(t, kHeader, status);
  EXPECT_NE(status, 0) << out;
  EXPECT_NE(out.find("held ticks for 1 goal(s) only"), std::string::npos) << out;
}

}  // namespace
}  // namespace cemrl
