// The evaluation protocol's episode seeds (evaluator.h, docs/results.md "Protocol"):
// test episodes keep seed + e (every reported number is kDefaultEvalSeed + e), episodes
// on the training tasks (model selection, cemrl_eval --tasks train) get bit 63 on top,
// and a seed argument that would let the two ranges meet is refused. For goal-direction
// and mixed task sets both splits hold the same tasks, so without the disjoint seeds a
// selection episode would be a test episode; the test runs every shipped config's
// evaluator on both splits from edge seeds and checks that no selection episode starts
// where a test episode does.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "cemrl/config/cemrl_config.h"
#include "cemrl/train/cemrl_trainer.h"
#include "cemrl/config/config_lookup.h"
#include "cemrl/train/evaluator.h"
#include "run_command.h"

namespace cemrl {
namespace {

constexpr uint64_t kTop = uint64_t{1} << 63;  // first seed no run may reach
constexpr int kEpisodes = 4;

// Seed arguments at the edges of what is allowed for kEpisodes episodes: the smallest,
// the reported one, one whose run crosses 2^32 (std::seed_seq keeps 32 bits per value),
// and the largest.
const std::vector<uint64_t> kEdgeSeeds = {0, kDefaultEvalSeed, (uint64_t{1} << 32) - 2,
                                          kTop - kEpisodes};

TEST(EvalSeeds, TestEpisodesKeepTheSeedsEveryReportedNumberWasMeasuredOn) {
  for (int e = 0; e < 100; ++e) {
    ASSERT_EQ(episodeSeed(TaskSplit::Test, kDefaultEvalSeed, e), kDefaultEvalSeed + e);
  }
  EXPECT_EQ(episodeSeed(TaskSplit::Test, 0, 0), 0u);
  EXPECT_EQ(episodeSeed(TaskSplit::Test, kTop - 1, 0), kTop - 1);
}

TEST(EvalSeeds, SelectionSeedsAndTestSeedsNeverMeetForAnyAllowedSeed) {
  std::set<uint64_t> test, selection;
  for (uint64_t seed : kEdgeSeeds) {
    for (int e = 0; e < kEpisodes; ++e) {
      const uint64_t t = episodeSeed(TaskSplit::Test, seed, e);
      const uint64_t s = episodeSeed(TaskSplit::Train, seed, e);
      EXPECT_LT(t, kTop) << "test seed " << seed << " + " << e;
      EXPECT_GE(s, kTop) << "selection seed " << seed << " + " << e;
      EXPECT_EQ(s - kTop, t) << "the same episode index, only the split bit apart";
      test.insert(t);
      selection.insert(s);
    }
  }
  EXPECT_EQ(test.size(), kEdgeSeeds.size() * kEpisodes) << "distinct per seed and episode";
  EXPECT_EQ(selection.size(), test.size());
  for (uint64_t s : selection) EXPECT_EQ(test.count(s), 0u) << "seed " << s << " in both";
  // The largest allowed seed for one episode gives the largest selection seed: nothing
  // wraps round onto the test range.
  EXPECT_EQ(episodeSeed(TaskSplit::Train, kTop - 1, 0), std::numeric_limits<uint64_t>::max());
}

TEST(EvalSeeds, RefusesASeedWhoseEpisodesWouldReachTheSelectionRange) {
  EXPECT_NO_THROW(checkEpisodeSeeds(kTop - 10, 10));
  EXPECT_NO_THROW(checkEpisodeSeeds(std::numeric_limits<uint64_t>::max(), 0));
  EXPECT_EQ(episodeSeedsAvailable(kTop - 10), 10u);
  EXPECT_EQ(episodeSeedsAvailable(kTop), 0u);
  try {
    checkEpisodeSeeds(kTop - 10, 11);
    FAIL() << "seed 2^63 - 10 with 11 episodes reaches 2^63";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("seed 9223372036854775798 with 11 episodes"), std::string::npos) << what;
    EXPECT_NE(what.find("largest seed for 11 episodes is 9223372036854775797"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("model selection"), std::string::npos) << what;
  }
  for (TaskSplit split : {TaskSplit::Train, TaskSplit::Test}) {
    EXPECT_THROW(episodeSeed(split, kTop, 0), std::invalid_argument);
    EXPECT_THROW(episodeSeed(split, kTop - 3, 3), std::invalid_argument);
    EXPECT_THROW(episodeSeed(split, std::numeric_limits<uint64_t>::max(), 0),
                 std::invalid_argument);
    EXPECT_THROW(episodeSeed(split, 0, -1), std::invalid_argument);
  }
  EXPECT_THROW(checkEpisodeSeeds(0, -1), std::invalid_argument);
}

// What the evaluator ran: per episode the seed it reports and the state it reset to.
struct Episode {
  uint64_t seed = 0;
  std::vector<double> start;
};

std::vector<Episode> episodes(Evaluator& evaluator, TaskSplit split, uint64_t seed) {
  evaluator.setTaskSplit(split);
  std::map<int, Episode> seen;
  evaluator.run(kEpisodes, true, seed, [&](const EvalTick& tick) {
    if (seen.count(tick.episode)) return;
    const Eigen::VectorXd& s = tick.transition->state;
    seen[tick.episode] = Episode{tick.episode_seed, std::vector<double>(s.data(), s.data() + s.size())};
  });
  std::vector<Episode> out;
  for (const auto& [e, ep] : seen) out.push_back(ep);
  return out;
}

TEST(EvalSeeds, NoSelectionEpisodeIsATestEpisodeInAnyShippedConfig) {
  const std::vector<std::string> names = shippedConfigNames();
  ASSERT_GE(names.size(), 10u) << "config/*.yaml not found under " << packageDir();
  std::set<std::string> families_seen;
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    CemrlConfig config = CemrlConfig::fromFile(configPath(name));
    // A few ticks per episode are enough to see where each one starts.
    config.eval.episode_length = 3;
    // The start states differ between seeds only through the reset noise.
    ASSERT_GT(config.env.reset_noise_qpos, 0.0);
    families_seen.insert(config.env.tasks.mixed() ? "mixed" : toString(config.env.tasks.family));
    CemrlModel model(config);
    Evaluator evaluator(config, model);
    std::vector<Episode> test, selection;
    for (uint64_t seed : kEdgeSeeds) {
      const std::vector<Episode> t = episodes(evaluator, TaskSplit::Test, seed);
      const std::vector<Episode> s = episodes(evaluator, TaskSplit::Train, seed);
      ASSERT_EQ(t.size(), static_cast<size_t>(kEpisodes));
      ASSERT_EQ(s.size(), static_cast<size_t>(kEpisodes));
      for (int e = 0; e < kEpisodes; ++e) {
        EXPECT_EQ(t[e].seed, seed + e) << "test episodes keep seed + e";
        EXPECT_EQ(s[e].seed, (seed + e) | kTop) << "selection episodes: bit 63 on top";
      }
      test.insert(test.end(), t.begin(), t.end());
      selection.insert(selection.end(), s.begin(), s.end());
    }
    for (const Episode& s : selection) {
      for (const Episode& t : test) {
        ASSERT_NE(s.seed, t.seed);
        ASSERT_NE(s.start, t.start) << "selection episode seed " << s.seed
                                    << " starts where test episode seed " << t.seed << " does";
      }
    }
  }
  // The families whose two splits coincide are among those checked.
  EXPECT_TRUE(families_seen.count("goal_direction")) << "no goal-direction config";
  EXPECT_TRUE(families_seen.count("mixed")) << "no mixed-task config";
}

TEST(EvalSeeds, EvaluatorRefusesSeedsReachingTheSelectionRangeBeforeAnyEpisode) {
  CemrlConfig config = CemrlConfig::fromFile(configPath("cheetah_non_stationary_dir"));
  config.eval.episode_length = 3;
  CemrlModel model(config);
  Evaluator evaluator(config, model);
  int ticks = 0;
  for (TaskSplit split : {TaskSplit::Train, TaskSplit::Test}) {
    evaluator.setTaskSplit(split);
    EXPECT_THROW(evaluator.run(kEpisodes, true, kTop - kEpisodes + 1, [&](const EvalTick&) { ++ticks; }),
                 std::invalid_argument);
  }
  EXPECT_EQ(ticks, 0) << "refused before the first episode, not in the middle of the run";
}

TEST(EvalSeeds, CemrlEvalRefusesSuchASeedWithTheReasonBeforeLoading) {
  const std::string eval = siblingProgram("cemrl_eval");
  ASSERT_TRUE(std::filesystem::exists(eval)) << eval;
  int status = 0;
  // The checkpoint does not exist: the seed must be refused first, with its own message.
  const std::string out = runCommand(eval + " --checkpoint /nonexistent.ckpt --tasks train"
                                            " --episodes 2 --seed 9223372036854775807 2>&1",
                                     status);
  EXPECT_NE(status, 0) << out;
  EXPECT_NE(out.find("largest seed for 2 episodes is 9223372036854775806"), std::string::npos)
      << out;
  EXPECT_EQ(out.find("nonexistent"), std::string::npos) << "the seed before the file: " << out;
  // The largest allowed seed passes the check and fails on the missing file instead.
  const std::string ok = runCommand(eval + " --checkpoint /nonexistent.ckpt --tasks train"
                                           " --episodes 2 --seed 9223372036854775806 2>&1",
                                    status);
  EXPECT_NE(status, 0) << ok;
  EXPECT_NE(ok.find("nonexistent"), std::string::npos) << ok;
}

// PEARL's few-shot protocol runs on the test tasks with test seeds (seed ... seed +
// episodes * n - 1): cemrl_eval leaves it out of a --tasks train run, where it would put
// test episodes into a selection, and refuses a seed whose few-shot episodes would reach
// 2^63 though the zero-shot ones do not.
TEST(EvalSeeds, CemrlEvalKeepsPearlsFewShotTestEpisodesOutOfSelection) {
  // The shipped pearl config, shrunk to seconds: only sizes and counts change.
  YAML::Node root = YAML::LoadFile(packageDir() + "/config/cheetah_stationary_vel_pearl.yaml");
  root["encoder"]["hidden"] = std::vector<int>{16};
  root["decoder"]["hidden"] = std::vector<int>{16};
  root["sac"]["hidden"] = std::vector<int>{16, 16};
  root["reconstruction"]["max_steps"] = 20;
  root["reconstruction"]["batch_size"] = 16;
  root["train"]["epochs"] = 1;
  root["train"]["collect_episodes"] = 4;
  root["train"]["sac_steps"] = 10;
  root["train"]["sac_batch_size"] = 16;
  root["train"]["buffer_capacity"] = 2000;
  root["eval"]["episodes"] = 1;
  root["eval"]["episode_length"] = 20;
  const CemrlConfig config = CemrlConfig::fromYaml(root);
  ASSERT_EQ(config.train.context_mode, ContextMode::Pearl);
  const std::string dir = testing::TempDir() + "cemrl_eval_seeds_pearl";
  std::filesystem::remove_all(dir);
  CemrlTrainer(config, dir).run();
  const std::string eval = siblingProgram("cemrl_eval") + " --checkpoint " + dir + "/model.ckpt";

  int status = 0;
  std::string out = runCommand(eval + " --episodes 2 --tasks train 2>&1", status);
  EXPECT_EQ(status, 0) << out;
  EXPECT_NE(out.find("few-shot (PEARL protocol): test tasks only, not run with --tasks train"),
            std::string::npos)
      << out;
  EXPECT_EQ(out.find("few-shot last episode"), std::string::npos) << out;

  out = runCommand(eval + " --episodes 2 2>&1", status);
  EXPECT_EQ(status, 0) << out;
  EXPECT_NE(out.find("few-shot last episode"), std::string::npos) << "on the test tasks: " << out;

  // 2 zero-shot episodes fit below 2^63 from 2^63 - 2; 2 x 3 few-shot ones do not.
  out = runCommand(eval + " --episodes 2 --few-shot-episodes 3 --seed 9223372036854775806 2>&1",
                   status);
  EXPECT_NE(status, 0) << out;
  EXPECT_NE(out.find("with 6 episodes would use episode seeds from 2^63"), std::string::npos)
      << out;
}

}  // namespace
}  // namespace cemrl
