// The shipped cheetah-mixed-tasks and cheetah-continual-dir configs train end to end: one
// tiny epoch (the config's environment, networks and loop shrunk) collects, trains,
// evaluates and writes a checkpoint that loads.
#include <filesystem>
#include <set>

#include <gtest/gtest.h>

#include "cemrl/train/cemrl_trainer.h"

namespace cemrl {
namespace {

// The shipped file with small sizes, edited as YAML: checkpoints rebuild their networks
// from the config text, so the text must say what the networks are.
CemrlConfig tiny(const std::string& name) {
  YAML::Node root = YAML::LoadFile(packageDir() + "/config/" + name + ".yaml");
  root["env"]["episode_length"] = 30;
  root["encoder"]["hidden"] = std::vector<int>{16};
  root["encoder"]["context_length"] = 4;
  root["decoder"]["hidden"] = std::vector<int>{16};
  YAML::Node rec = root["reconstruction"];
  rec["batch_size"] = 32;
  rec["max_steps"] = 20;
  rec["eval_interval"] = 10;
  rec["patience"] = 20;
  root["sac"]["hidden"] = std::vector<int>{16, 16};
  YAML::Node train = root["train"];
  train["epochs"] = 1;
  train["buffer_capacity"] = 2000;
  train["collect_episodes"] = 6;
  train["sac_steps"] = 10;
  train["sac_batch_size"] = 32;
  YAML::Node eval = root["eval"];
  eval["episodes"] = 3;
  eval["episode_length"] = 30;
  eval["switching"]["min_interval_steps"] = 5;
  eval["switching"]["max_interval_steps"] = 10;
  return CemrlConfig::fromYaml(root);
}

std::string freshDir(const std::string& name) {
  const std::string dir = testing::TempDir() + "cemrl_new_env_" + name;
  std::filesystem::remove_all(dir);
  return dir;
}

TEST(NewEnvironmentRuns, MixedTasksOneEpoch) {
  const CemrlConfig c = tiny("cheetah_mixed_tasks");
  const std::string dir = freshDir("mixed");
  CemrlTrainer trainer(c, dir);
  const EpochLog log = trainer.runEpoch();
  EXPECT_EQ(trainer.model().env_steps, 180u);
  ASSERT_TRUE(log.evaluated);
  // Evaluation with switches: every base task reported, the ticks add up.
  ASSERT_EQ(log.eval_switch.base_tasks.size(), 3u);
  long ticks = 0;
  for (const auto& b : log.eval_switch.base_tasks) {
    ticks += b.ticks;
    EXPECT_EQ(b.most_likely_class.size(), 3u);
  }
  EXPECT_EQ(ticks, 90);
  EXPECT_TRUE(std::isfinite(log.eval_switch.mean_return));
  trainer.saveCheckpoint();
  auto loaded = CemrlModel::load(dir + "/model.ckpt");
  EXPECT_EQ(loaded->config().env.tasks.baseTasks().size(), 3u);
  EXPECT_EQ(loaded->config().encoder.num_classes, 3);
}

TEST(NewEnvironmentRuns, ContinualDirOneEpoch) {
  const CemrlConfig c = tiny("cheetah_continual_dir");
  CemrlTrainer trainer(c, freshDir("continual"));
  const EpochLog log = trainer.runEpoch();
  EXPECT_EQ(trainer.model().env_steps, 180u);
  ASSERT_TRUE(log.evaluated);
  EXPECT_TRUE(std::isfinite(log.eval_fixed.mean_return));
}

}  // namespace
}  // namespace cemrl
