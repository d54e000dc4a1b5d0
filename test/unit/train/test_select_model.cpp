// scripts/select_model.sh on a real run: it evaluates every kept model in epoch order
// with the built cemrl_eval, on the training tasks with seeds no test episode uses
// (refusing an evaluator that does not state them), writes its table and names the best line's file (the best
// mean among the models that hold their goals on CEMRL_MIN_HELD percent of the ticks and
// whose direction classes did not merge, else the best mean of all with a warning), the same table with models evaluated side
// by side; without kept models or with a bad setting it stops with a message.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cemrl/env/env_config.h"
#include "cemrl/config/cemrl_config.h"
#include "cemrl/train/cemrl_trainer.h"
#include "run_command.h"
#include "tiny_config.h"

namespace cemrl {
namespace {

std::string siblingEval() { return siblingProgram("cemrl_eval"); }

std::string selectModel(const std::string& dir, int& status, int jobs = 1,
                        const std::string& env = "", const std::string& eval = siblingEval()) {
  return runCommand(env + " CEMRL_EVAL=" + eval + " " + packageDir() +
                        "/scripts/select_model.sh " + dir + " 2 " + std::to_string(jobs) + " 2>&1",
                    status);
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

struct Row {
  int epoch = 0;
  long steps = 0;
  double fixed = 0, switching = 0, mean = 0, held = 0;
  std::string file;
};

// The row select_model.sh must name for a CEMRL_MIN_HELD of min_held: the first of the
// highest mean among those holding at least min_held, else among all.
const Row& expectedBest(const std::vector<Row>& rows, double min_held, bool& any_holds) {
  const Row* best = nullptr;
  any_holds = false;
  for (const Row& r : rows) any_holds = any_holds || r.held >= min_held;
  for (const Row& r : rows) {
    if (any_holds && r.held < min_held) continue;
    if (!best || r.mean > best->mean) best = &r;
  }
  return *best;
}

TEST(SelectModel, RanksEveryKeptModelInEpochOrderAndNamesTheBest) {
  ASSERT_TRUE(std::filesystem::exists(siblingEval())) << siblingEval();
  // Goals held for 10-20 ticks: the held share needs ticks after exclude_after_change.
  CemrlConfig config = CemrlConfig::fromText(tinyConfigWith("eval", "exclude_after_change: 2"));
  config.train.epochs = 11;  // kept 9, 10, 11: epoch order is not the names' order
  const std::string dir = testing::TempDir() + "cemrl_select_model";
  std::filesystem::remove_all(dir);
  CemrlTrainer trainer(config, dir);
  trainer.keepModelsFrom(9);
  trainer.run();

  int status = 0;
  const std::string out = selectModel(dir, status);
  ASSERT_EQ(status, 0) << out;
  std::ifstream table(dir + "/models/selection.txt");
  ASSERT_TRUE(table) << out;
  std::string line;
  std::getline(table, line);
  EXPECT_EQ(line.rfind("# cemrl_eval --tasks train --episodes 2 (episode seeds (1000000 + e) + 2^63", 0), 0u) << line;
  EXPECT_NE(line.find("mean held% classes file"), std::string::npos) << line;
  std::vector<Row> rows;
  while (std::getline(table, line)) {
    std::istringstream in(line);
    Row r;
    std::string classes;
    in >> r.epoch >> r.steps >> r.fixed >> r.switching >> r.mean >> r.held >> classes >> r.file;
    ASSERT_TRUE(in) << line;  // a velocity task: a number, not "-"
    EXPECT_EQ(classes, "-") << "one class, no verdict";
    rows.push_back(r);
  }
  ASSERT_EQ(rows.size(), 3u) << out;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const int epoch = 9 + static_cast<int>(i);
    EXPECT_EQ(rows[i].epoch, epoch);
    EXPECT_EQ(rows[i].steps, epoch * 80L);  // 2 episodes of 40 steps per epoch
    EXPECT_EQ(rows[i].file, dir + "/models/model_" + std::to_string(epoch) + ".ckpt");
    EXPECT_NEAR(rows[i].mean, 0.5 * (rows[i].fixed + rows[i].switching), 0.051);
    EXPECT_LT(rows[i].fixed, 0.0);  // velocity tracking: every return is negative
    EXPECT_GE(rows[i].held, 0.0);
    EXPECT_LE(rows[i].held, 100.0);
  }
  bool any_holds = false;
  const Row& best = expectedBest(rows, 99.0, any_holds);
  EXPECT_NE(out.find("best: " + best.file + " (held "), std::string::npos) << out;
  EXPECT_EQ(out.find("warning: no model holds") != std::string::npos, !any_holds) << out;

  // Three models on two jobs: one waits for a free job, and the lines keep epoch order.
  const std::string table1 = readFile(dir + "/models/selection.txt");
  const std::string out2 = selectModel(dir, status, 2);  // the default threshold again
  ASSERT_EQ(status, 0) << out2;
  EXPECT_EQ(readFile(dir + "/models/selection.txt"), table1);
  EXPECT_EQ(out2, out);
}

// A stand-in for cemrl_eval that prints, per model file, the lines select_model.sh reads:
// the ranking rule is checked on returns and held shares chosen to tell the rules apart.
std::string writeFakeEval(const std::string& dir) {
  const std::string path = dir + "/fake_eval.sh";
  std::ofstream out(path);
  out << R"SH(#!/bin/bash
# model file -> "epoch fixed switching held classes" ("none": no such line; velocity
# models have no class line, direction models no velocity line)
declare -A row=([model_1.ckpt]="1 -90 -110 95.0 none" [model_2.ckpt]="2 -110 -130 99.5 none"
                [model_3.ckpt]="3 -100 -120 99.0 none" [model_4.ckpt]="4 -120 -140 100.0 none"
                [model_5.ckpt]="5 -80 -100 nan none"
                [model_6.ckpt]="6 3000 2000 none merged" [model_7.ckpt]="7 2500 1500 none separated"
                [model_8.ckpt]="8 2000 1000 none separated")
read -r epoch fixed switching held classes <<<"${row[$(basename "$2")]}"
echo "checkpoint $2 (version 9, $((epoch * 1000)) env steps, epoch $epoch)"
[ -n "$FAKE_EVAL_OLD" ] || echo "on the training tasks, episode seeds (1000000 + e) + 2^63, e = 0..1: no test episode's"
return=$switching
[[ " $* " == *" --no-switch "* ]] && return=$fixed
echo "as configured (none)         mean return $return"
[ "$held" = none ] || echo "  velocity error after settling 0.1 m/s; 7 goals, 100% reached within 0.3 m/s after 9.0 ticks on average; $held% of the ticks after settling within it"
[ "$classes" = none ] || echo "  classes after settling: direction -1 on class 0 (90.0%), direction +1 on class 1 (99.0%); 94.5% of the ticks on their direction's class; classes $classes"
)SH";
  out.close();
  std::filesystem::permissions(path, std::filesystem::perms::owner_all);
  return path;
}

std::string selectWithFakeEval(const std::string& dir, const std::string& min_held,
                               int& status) {
  return selectModel(dir, status, 1, min_held.empty() ? "" : "CEMRL_MIN_HELD=" + min_held,
                     dir + "/fake_eval.sh");
}

// A fresh run directory `name` with the stand-in evaluator and empty model files for
// epochs first..last (the stand-in reads only their names).
std::string fakeRun(const std::string& name, int first, int last) {
  const std::string dir = testing::TempDir() + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir + "/models");
  writeFakeEval(dir);
  for (int e = first; e <= last; ++e) {
    std::ofstream(dir + "/models/model_" + std::to_string(e) + ".ckpt");
  }
  return dir;
}

TEST(SelectModel, NamesTheBestReturnAmongTheModelsThatHoldTheirGoals) {
  const std::string dir = fakeRun("cemrl_select_model_held_rule", 1, 4);
  const std::string model = dir + "/models/model_";
  // min_held -> the model named: 99 by default, met exactly by epoch 3.
  const std::vector<std::pair<std::string, int>> cases = {
      {"", 3}, {"99.5", 2}, {"100", 4}, {"0", 1}, {"95", 1}};
  for (const auto& [min_held, epoch] : cases) {
    int status = 0;
    const std::string out = selectWithFakeEval(dir, min_held, status);
    ASSERT_EQ(status, 0) << out;
    EXPECT_NE(out.find("best: " + model + std::to_string(epoch) + ".ckpt (held "),
              std::string::npos)
        << "CEMRL_MIN_HELD=" << min_held << "\n" << out;
    EXPECT_EQ(out.find("warning"), std::string::npos) << out;
  }
  EXPECT_NE(readFile(dir + "/models/selection.txt").find("3 3000 -100.0 -120.0 -110.0 99.0 - "),
            std::string::npos);

  // None holds enough: the best return of all, with a warning that says so.
  std::filesystem::remove(dir + "/models/model_2.ckpt");
  std::filesystem::remove(dir + "/models/model_3.ckpt");
  std::filesystem::remove(dir + "/models/model_4.ckpt");
  int status = 0;
  std::string out = selectWithFakeEval(dir, "", status);
  ASSERT_EQ(status, 0) << out;
  EXPECT_NE(out.find("warning: no model holds its goals on at least 99% of the ticks"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("best: " + model + "1.ckpt (held 95.0%"), std::string::npos) << out;

  // Nothing measured (no goal outlasts the settling time) is not a failure to hold.
  std::ofstream(dir + "/models/model_5.ckpt");
  out = selectWithFakeEval(dir, "", status);
  ASSERT_EQ(status, 0) << out;
  EXPECT_NE(readFile(dir + "/models/selection.txt").find("5 5000 -80.0 -100.0 -90.0 - - "),
            std::string::npos);
  EXPECT_NE(out.find("best: " + model + "5.ckpt (written to"), std::string::npos) << out;
  EXPECT_EQ(out.find("warning"), std::string::npos) << out;
}

TEST(SelectModel, PassesOverDirectionModelsWhoseClassesMerged) {
  const std::string dir = fakeRun("cemrl_select_model_classes", 6, 8);
  int status = 0;
  std::string out = selectWithFakeEval(dir, "", status);
  ASSERT_EQ(status, 0) << out;
  const std::string table = readFile(dir + "/models/selection.txt");
  EXPECT_NE(table.find("mean held% classes file"), std::string::npos) << table;
  EXPECT_NE(table.find("6 6000 3000.0 2000.0 2500.0 - merged "), std::string::npos) << table;
  EXPECT_NE(table.find("7 7000 2500.0 1500.0 2000.0 - separated "), std::string::npos) << table;
  // The merged model has the best return; the best separated one is named.
  const std::string model = dir + "/models/model_";
  EXPECT_NE(out.find("best: " + model + "7.ckpt (classes separated, written to"),
            std::string::npos)
      << out;
  EXPECT_EQ(out.find("warning"), std::string::npos) << out;

  // Only merged models: the best return of all, with a warning.
  std::filesystem::remove(dir + "/models/model_7.ckpt");
  std::filesystem::remove(dir + "/models/model_8.ckpt");
  out = selectWithFakeEval(dir, "", status);
  ASSERT_EQ(status, 0) << out;
  EXPECT_NE(out.find("with classes not merged; naming the best mean return of all"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("best: " + model + "6.ckpt (classes merged, written to"), std::string::npos)
      << out;
}

// An evaluator that does not state selection seeds apart from the test episodes' (an
// older cemrl_eval, which seeded --tasks train like the test episodes) would pick the
// direction models on test episodes: refused, and no table written.
TEST(SelectModel, RefusesAnEvaluatorWithoutSelectionSeeds) {
  const std::string dir = fakeRun("cemrl_select_model_old_eval", 1, 2);
  int status = 0;
  const std::string out =
      selectModel(dir, status, 1, "FAKE_EVAL_OLD=1", dir + "/fake_eval.sh");
  EXPECT_NE(status, 0) << out;
  EXPECT_NE(out.find("does not report selection seeds apart from the test episodes'"),
            std::string::npos)
      << out;
  EXPECT_FALSE(std::filesystem::exists(dir + "/models/selection.txt")) << out;
}

TEST(SelectModel, WithoutKeptModelsStopsWithAMessage) {
  const std::string dir = testing::TempDir() + "cemrl_select_model_none";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  int status = 0;
  const std::string out = selectModel(dir, status);
  EXPECT_NE(status, 0);
  EXPECT_NE(out.find("--keep-models-from"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(dir + "/models/selection.txt"));
}

TEST(SelectModel, RefusesAJobCountThatIsNotAPositiveInteger) {
  const std::string dir = testing::TempDir() + "cemrl_select_model_jobs";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  int status = 0;
  const std::string out = selectModel(dir, status, 0);
  EXPECT_NE(status, 0);
  EXPECT_NE(out.find("JOBS must be a positive integer, got '0'"), std::string::npos) << out;
}

TEST(SelectModel, RefusesAHeldThresholdThatIsNotAPercentage) {
  const std::string dir = testing::TempDir() + "cemrl_select_model_held";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  for (const std::string bad : {"101", "-5", "ninety"}) {
    int status = 0;
    const std::string out = selectModel(dir, status, 1, "CEMRL_MIN_HELD=" + bad);
    EXPECT_NE(status, 0);
    EXPECT_NE(out.find("CEMRL_MIN_HELD must be a percentage from 0 to 100, got '" + bad + "'"),
              std::string::npos)
        << out;
  }
}

}  // namespace
}  // namespace cemrl
