// The tools of issue 42's diagnosis, run as built: cemrl_eval's trace with --ablation all
// (one CSV field per column, though a variant's label holds a comma) and cemrl_probe (its
// reward terms add up to the reward, and it names why an episode ended).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cemrl/env/env_config.h"
#include "run_command.h"

namespace cemrl {
namespace {

// The fields of one CSV line, double quotes grouping (no escaped quotes inside).
std::vector<std::string> csvFields(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (char c : line) {
    if (c == '"') quoted = !quoted;
    else if (c == ',' && !quoted) fields.emplace_back();
    else fields.back() += c;
  }
  return fields;
}

TEST(DiagnosisTools, AblationTraceHasOneFieldPerColumnForEveryVariant) {
  const std::string eval = siblingProgram("cemrl_eval");
  ASSERT_TRUE(std::filesystem::exists(eval)) << eval;
  const std::string trace = testing::TempDir() + "cemrl_ablation_trace.csv";
  std::filesystem::remove(trace);
  int status = 0;
  const std::string out = runCommand(eval + " --checkpoint " + packageDir() +
                                         "/weights/hopper_non_stationary_vel/model.ckpt"
                                         " --episodes 1 --no-switch --ablation all --trace " +
                                         trace + " 2>&1",
                                     status);
  ASSERT_EQ(status, 0) << out;
  std::ifstream in(trace);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  const std::vector<std::string> header = csvFields(line);
  ASSERT_EQ(header.back(), "ablation");
  std::vector<std::string> labels;
  int rows = 0;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = csvFields(line);
    ASSERT_EQ(f.size(), header.size()) << "row " << rows + 2 << ": " << line;
    if (labels.empty() || labels.back() != f.back()) labels.push_back(f.back());
    ++rows;
  }
  EXPECT_GT(rows, 0);
  // The three variants in order, the noise one with its comma intact.
  EXPECT_EQ(labels, (std::vector<std::string>{"none", "z noise N(0, 5^2)", "constant z = 0"}));
}

TEST(DiagnosisTools, ProbeTermsAddUpAndTheEndIsNamed) {
  const std::string probe = siblingProgram("cemrl_probe");
  ASSERT_TRUE(std::filesystem::exists(probe)) << probe;
  const std::string trace = testing::TempDir() + "cemrl_probe_trace.csv";
  int status = 0;
  // Zero actions: the hopper tips over within a few hundred steps (166 on average over
  // 30 episodes, docs/runs/hopper_non_stationary_vel_diagnosis).
  const std::string out =
      runCommand(probe + " --config " + packageDir() + "/config/hopper_non_stationary_vel.yaml" +
                     " --policy zero --episodes 2 --task 1.5 --trace " + trace + " 2>&1",
                 status);
  ASSERT_EQ(status, 0) << out;
  EXPECT_NE(out.find("unhealthy angle="), std::string::npos) << out;
  EXPECT_NE(out.find("mean of 2:"), std::string::npos) << out;

  std::ifstream in(trace);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "episode,step,task_param,forward_velocity,height,attitude,reward,task,ctrl,"
                  "alive,contact,healthy,done");
  int rows = 0, done = 0;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = csvFields(line);
    ASSERT_EQ(f.size(), 13u) << line;
    const double reward = std::stod(f[6]), task = std::stod(f[7]), ctrl = std::stod(f[8]),
                 alive = std::stod(f[9]), contact = std::stod(f[10]);
    EXPECT_NEAR(task - ctrl + alive - contact, reward, 1e-8) << line;
    // With no action the task term is the goal-velocity term alone.
    EXPECT_NEAR(task, -std::abs(std::stod(f[3]) - 1.5), 1e-8) << line;
    EXPECT_DOUBLE_EQ(alive, 3.0) << "the shipped hopper's bonus, paid with termination on";
    done += f[12] == "1";
    ++rows;
  }
  EXPECT_EQ(done, 2) << "both episodes end unhealthy";
  EXPECT_GT(rows, 20);
  EXPECT_LT(rows, 1600) << "neither episode lives to its 800-step limit";
}

}  // namespace
}  // namespace cemrl
