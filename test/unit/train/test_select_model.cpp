// scripts/select_model.sh on a real run: it evaluates every kept model in epoch order
// with the built cemrl_eval, writes its table and names the best line's file, the same
// table with models evaluated side by side; without kept models it stops with a message.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cemrl/env/env_config.h"
#include "cemrl/train/cemrl_config.h"
#include "cemrl/train/cemrl_trainer.h"
#include "run_command.h"
#include "tiny_config.h"

namespace cemrl {
namespace {

std::string siblingEval() { return siblingProgram("cemrl_eval"); }

std::string selectModel(const std::string& dir, int& status, int jobs = 1) {
  return runCommand("CEMRL_EVAL=" + siblingEval() + " " + packageDir() + "/scripts/select_model.sh " +
                        dir + " 2 " + std::to_string(jobs) + " 2>&1",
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
  double fixed = 0, switching = 0, mean = 0;
  std::string file;
};

TEST(SelectModel, RanksEveryKeptModelInEpochOrderAndNamesTheBest) {
  ASSERT_TRUE(std::filesystem::exists(siblingEval())) << siblingEval();
  CemrlConfig config = CemrlConfig::fromText(kTinyConfig);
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
  EXPECT_EQ(line.rfind("# cemrl_eval --tasks train --episodes 2", 0), 0u) << line;
  std::vector<Row> rows;
  while (std::getline(table, line)) {
    std::istringstream in(line);
    Row r;
    in >> r.epoch >> r.steps >> r.fixed >> r.switching >> r.mean >> r.file;
    ASSERT_TRUE(in) << line;
    rows.push_back(r);
  }
  ASSERT_EQ(rows.size(), 3u) << out;
  const Row* best = &rows[0];
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const int epoch = 9 + static_cast<int>(i);
    EXPECT_EQ(rows[i].epoch, epoch);
    EXPECT_EQ(rows[i].steps, epoch * 80L);  // 2 episodes of 40 steps per epoch
    EXPECT_EQ(rows[i].file, dir + "/models/model_" + std::to_string(epoch) + ".ckpt");
    EXPECT_NEAR(rows[i].mean, 0.5 * (rows[i].fixed + rows[i].switching), 0.051);
    EXPECT_LT(rows[i].fixed, 0.0);  // velocity tracking: every return is negative
    if (rows[i].mean > best->mean) best = &rows[i];
  }
  EXPECT_NE(out.find("best: " + best->file), std::string::npos) << out;

  // Three models on two jobs: one waits for a free job, and the lines keep epoch order.
  const std::string table1 = readFile(dir + "/models/selection.txt");
  const std::string out2 = selectModel(dir, status, 2);
  ASSERT_EQ(status, 0) << out2;
  EXPECT_EQ(readFile(dir + "/models/selection.txt"), table1);
  EXPECT_EQ(out2, out);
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

}  // namespace
}  // namespace cemrl
