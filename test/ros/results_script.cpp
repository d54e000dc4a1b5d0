// scripts/results.sh on a model trained here: every number file, every plot and a bag
// recorded through the node graph (the demo launch file against rostest's master).
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>

#include "../unit/train/run_command.h"
#include "cemrl/env/env_config.h"
#include "cemrl/config/cemrl_config.h"
#include "cemrl/train/cemrl_trainer.h"
#include "trainer_fixture.h"

namespace {

namespace fs = std::filesystem;

// Small enough to train in a second, with an evaluation per epoch (the learning curve
// plots it) and goal changes inside episodes that last longer than the encoding plots'
// 20 settling ticks (they rank several goals, on ticks after the settling).
constexpr const char* kConfig = R"(
env:
  robot: half_cheetah
  episode_length: 40
  trigger: {mode: time, min_interval_steps: 25, max_interval_steps: 35}
encoder: {hidden: [16], context_length: 4}
decoder: {hidden: [16]}
reconstruction: {batch_size: 32, max_steps: 30, eval_interval: 10, patience: 20}
sac: {hidden: [16, 16]}
train: {epochs: 3, seed: 5, buffer_capacity: 1000, collect_episodes: 2, sac_steps: 20, sac_batch_size: 32}
eval:
  episodes: 1
  episode_length: 80
  switching: {mode: time, min_interval_steps: 30, max_interval_steps: 40}
)";

constexpr int kGraphSeconds = 8;

std::string read(const fs::path& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The catkin workspace of this binary: <ws>/devel/lib/cemrl_ros/<this test>.
fs::path workspace() {
  return fs::path(cemrl::siblingProgram("cemrl_eval"))
      .parent_path()
      .parent_path()
      .parent_path()
      .parent_path();
}

// Messages on `topic`, named with or without the leading slash (rosbag record keeps
// the name it was given).
std::size_t messagesOn(rosbag::Bag& bag, const std::string& topic) {
  rosbag::View view(bag, rosbag::TopicQuery(std::vector<std::string>{topic, "/" + topic}));
  return view.size();
}

TEST(ResultsScript, WritesEveryNumberPlotAndTheGraphBag) {
  const fs::path tmp = trainer_test::makeTempDir("cemrl_results_script_");
  const fs::path runDir = tmp / "run", out = tmp / "out";
  cemrl::CemrlTrainer(cemrl::CemrlConfig::fromText(kConfig), runDir.string()).run();
  ASSERT_TRUE(fs::exists(runDir / "model.ckpt"));

  int status = 0;
  const std::string log =
      cemrl::runCommand("CEMRL_WS=" + workspace().string() +
                            " MORE_EPISODES=3 GRAPH_SECONDS=" + std::to_string(kGraphSeconds) +
                            " " + cemrl::packageDir() + "/scripts/results.sh " + runDir.string() +
                            " " + out.string() + " cheetah-non-stationary-vel 2 2>&1",
                        status);
  ASSERT_EQ(status, 0) << log;

  for (const char* name :
       {"eval_switch.txt", "eval_switch.csv", "eval_fixed.txt", "eval_fixed.csv", "eval_env.txt",
        "eval_env.csv", "eval_switch_more.txt", "eval_fixed_more.txt", "learning_curve.png",
        "switch_encoding.png", "switch_encoding.txt", "fixed_encoding.png", "fixed_encoding.txt",
        "env_encoding.png", "env_encoding.txt", "graph.bag", "graph_velocity.png",
        "graph_belief.png"}) {
    EXPECT_TRUE(fs::exists(out / name) && fs::file_size(out / name) > 0) << name << "\n" << log;
  }
  EXPECT_NE(read(out / "eval_fixed.txt").find("2 episodes of 80 steps, task fixed per episode"),
            std::string::npos);
  EXPECT_NE(read(out / "eval_fixed_more.txt").find("3 episodes of 80 steps, task fixed"),
            std::string::npos);
  EXPECT_NE(read(out / "eval_switch_more.txt").find("3 episodes of 80 steps, task switches"),
            std::string::npos);
  for (const char* kind : {"switch", "fixed", "env"}) {
    const std::string text = read(out / (std::string(kind) + "_encoding.txt"));
    EXPECT_NE(text.find("spearman_rho "), std::string::npos) << kind << ": " << text;
  }

  // The graph ran at 20 Hz for most of the recording: transitions and a belief per tick.
  rosbag::Bag bag(out.string() + "/graph.bag", rosbag::bagmode::Read);
  const std::size_t transitions = messagesOn(bag, "transition");
  EXPECT_GE(transitions, static_cast<std::size_t>(20 * kGraphSeconds / 4)) << log;
  EXPECT_LE(transitions, static_cast<std::size_t>(20 * (kGraphSeconds + 1)));
  EXPECT_GE(messagesOn(bag, "belief"), transitions / 2);
  if (!HasFailure()) fs::remove_all(tmp);
}

}  // namespace

// No ros::init: the test talks to the graph only through the script's roslaunch and
// rosbag, which read rostest's master from the environment.
int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
