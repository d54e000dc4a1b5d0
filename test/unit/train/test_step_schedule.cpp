// Settings scheduled over env steps: SAC's target entropy (sac.target_entropy_final,
// sac.target_entropy_anneal_steps) and the critics' learning rate (sac.q_lr_final,
// sac.q_lr_anneal_steps). The schedule's values, its config keys, and that the trainer
// sets what its updates use from the steps collected.
#include <gtest/gtest.h>

#include <filesystem>
#include <algorithm>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cemrl/config/cemrl_config.h"
#include "cemrl/train/cemrl_trainer.h"
#include "cemrl/config/step_schedule.h"
#include "tiny_config.h"

namespace cemrl {
namespace {

std::string withSac(const std::string& keys) { return tinyConfigWith("sac", keys); }

// The last column of a tiny run's progress.csv: its header, then epoch 1's and 2's values.
// progress.csv's column `name`: its header entry, then its value in each row.
std::vector<std::string> column(const std::string& dir, const std::string& name) {
  std::ifstream csv(dir + "/progress.csv");
  std::vector<std::string> out;
  int index = -1;
  for (std::string line; std::getline(csv, line);) {
    std::vector<std::string> fields;
    std::stringstream row(line);
    for (std::string field; std::getline(row, field, ',');) fields.push_back(field);
    if (index < 0) {
      index = static_cast<int>(std::find(fields.begin(), fields.end(), name) - fields.begin());
      if (index == static_cast<int>(fields.size())) return out;
    }
    out.push_back(fields.at(index));
  }
  return out;
}

// Each of `bad` (keys of the sac section) is refused with a message naming `key`.
void expectRefused(std::initializer_list<const char*> bad, const std::string& key) {
  for (const char* keys : bad) {
    try {
      CemrlConfig::fromText(withSac(keys));
      ADD_FAILURE() << "accepted: " << keys;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
}

TEST(StepSchedule, HoldsThenAnnealsLinearlyThenHolds) {
  StepSchedule s;
  s.final = -6.0;
  s.start_step = 1000;
  s.end_step = 3000;
  EXPECT_DOUBLE_EQ(s.at(0.0, 0), 0.0);
  EXPECT_DOUBLE_EQ(s.at(0.0, 1000), 0.0);
  EXPECT_DOUBLE_EQ(s.at(0.0, 1500), -1.5);
  EXPECT_DOUBLE_EQ(s.at(0.0, 2000), -3.0);
  EXPECT_DOUBLE_EQ(s.at(0.0, 3000), -6.0);
  EXPECT_DOUBLE_EQ(s.at(0.0, 1000000), -6.0);
  // start == end: a step at that point, no division by zero.
  s.end_step = 1000;
  EXPECT_DOUBLE_EQ(s.at(2.0, 999), 2.0);
  EXPECT_DOUBLE_EQ(s.at(2.0, 1001), -6.0);
  // Without a final value the target never moves.
  EXPECT_DOUBLE_EQ(StepSchedule{}.at(-3.0, 1000000), -3.0);
}

TEST(StepSchedule, EntropyConfigKeysAndTheirErrors) {
  EXPECT_FALSE(CemrlConfig::fromText(kTinyConfig).entropy_schedule.active());
  const CemrlConfig c = CemrlConfig::fromText(withSac(
      "target_entropy: 0, target_entropy_final: -6, target_entropy_anneal_steps: [60000, 140000]"));
  ASSERT_TRUE(c.entropy_schedule.active());
  EXPECT_DOUBLE_EQ(*c.entropy_schedule.final, -6.0);
  EXPECT_EQ(c.entropy_schedule.start_step, 60000u);
  EXPECT_EQ(c.entropy_schedule.end_step, 140000u);
  expectRefused({"target_entropy_final: -6",  // no steps
                 "target_entropy_final: -6, target_entropy_anneal_steps: [100]",
                 "target_entropy_final: -6, target_entropy_anneal_steps: [200, 100]",
                 "target_entropy_final: -6, target_entropy_anneal_steps: [-5, 100]",
                 "target_entropy_final: .nan, target_entropy_anneal_steps: [0, 100]",
                 "target_entropy_anneal_steps: [0, 100]"},  // no final value
                "target_entropy_");
}

// The tiny run collects 2 episodes of 40 steps per epoch: 80 steps before epoch 1's updates,
// 160 before epoch 2's.
TEST(StepSchedule, TheTrainerUpdatesOnTheScheduledTarget) {
  const std::string dir = testing::TempDir() + "cemrl_entropy_schedule";
  std::filesystem::remove_all(dir);
  CemrlTrainer trainer(
      CemrlConfig::fromText(withSac("target_entropy: 1, target_entropy_final: -3, "
                                    "target_entropy_anneal_steps: [0, 320]")),
      dir);
  trainer.run();
  EXPECT_FLOAT_EQ(trainer.model().sac().targetEntropy(), -1.0f);  // 1 + 160/320 * (-4)
  // The log shows each epoch's target, in its own column.
  EXPECT_EQ(column(dir, "target_entropy"), (std::vector<std::string>{"target_entropy",
                                                       "0",  // 1 + 80/320 * (-4)
                                                       "-1"}));
}

TEST(StepSchedule, CriticLearningRateConfigKeysAndTheirErrors) {
  const CemrlConfig plain = CemrlConfig::fromText(kTinyConfig);
  EXPECT_FALSE(plain.q_lr_schedule.active());
  const CemrlConfig c = CemrlConfig::fromText(
      withSac("q_lr: 1.0e-3, q_lr_final: 3.0e-4, q_lr_anneal_steps: [100000, 150000]"));
  ASSERT_TRUE(c.q_lr_schedule.active());
  EXPECT_FALSE(c.entropy_schedule.active());
  EXPECT_DOUBLE_EQ(*c.q_lr_schedule.final, 3e-4);
  EXPECT_EQ(c.q_lr_schedule.start_step, 100000u);
  EXPECT_EQ(c.q_lr_schedule.end_step, 150000u);
  EXPECT_DOUBLE_EQ(c.q_lr_schedule.at(c.sac.q_lr, 125000), 6.5e-4);
  expectRefused({"q_lr_final: 3.0e-4",  // no steps
                 "q_lr_final: 0, q_lr_anneal_steps: [0, 100]",
                 "q_lr_final: -1.0e-4, q_lr_anneal_steps: [0, 100]",
                 "q_lr_final: .inf, q_lr_anneal_steps: [0, 100]",
                 "q_lr_final: 3.0e-4, q_lr_anneal_steps: [200, 100]",
                 "q_lr_anneal_steps: [0, 100]"},  // no final value
                "q_lr_");
}

// Both critics take the scheduled rate, the actor and the temperature keep theirs, and
// the log shows the rate each epoch's updates used.
TEST(StepSchedule, TheTrainerUpdatesTheCriticsAtTheScheduledRate) {
  const std::string dir = testing::TempDir() + "cemrl_q_lr_schedule";
  std::filesystem::remove_all(dir);
  CemrlTrainer trainer(
      CemrlConfig::fromText(withSac("lr: 2.0e-4, q_lr: 1.0e-3, q_lr_final: 5.0e-4, "
                                    "q_lr_anneal_steps: [80, 240]")),
      dir);
  trainer.run();
  auto& sac = trainer.model().sac();
  EXPECT_DOUBLE_EQ(sac.q1Optimizer().learningRate(), 1e-3 + 80.0 / 160.0 * (5e-4 - 1e-3));
  EXPECT_DOUBLE_EQ(sac.q2Optimizer().learningRate(), sac.q1Optimizer().learningRate());
  EXPECT_DOUBLE_EQ(sac.policyOptimizer().learningRate(), 2e-4);
  EXPECT_DOUBLE_EQ(sac.alphaOptimizer().learningRate(), 2e-4);
  EXPECT_EQ(column(dir, "q_lr"), (std::vector<std::string>{"q_lr",
                                                       "0.001",       // 80 steps: not started
                                                       "0.00075"}));  // 160 steps: halfway
}

}  // namespace
}  // namespace cemrl
