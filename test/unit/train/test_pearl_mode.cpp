// The PEARL-style baseline (train.context_mode: pearl): config checks, contexts from the
// same task's other episodes, the few-shot protocol without leaks, determinism, resume,
// and the shipped config through the real trainer and cemrl_eval.
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "cemrl/train/cemrl_trainer.h"
#include "cemrl/train/few_shot_evaluator.h"
#include "cemrl/train/pearl_context.h"
#include "run_command.h"

namespace cemrl {
namespace {

const char* kTinyPearl = R"(
env:
  episode_length: 30
  trigger: {mode: none}
  tasks: {num_train: 3, num_test: 3}
encoder: {hidden: [16], context_length: 6}
decoder: {hidden: [16]}
reconstruction: {batch_size: 16, max_steps: 20, eval_interval: 10, patience: 20}
sac: {hidden: [16, 16]}
train: {context_mode: pearl, epochs: 2, seed: 5, buffer_capacity: 2000, collect_episodes: 4,
        pearl_episodes_per_task: 2, sac_steps: 10, sac_batch_size: 16}
eval: {episodes: 1, episode_length: 20, few_shot_episodes: 2}
)";

std::string freshDir(const std::string& name) {
  const std::string dir = testing::TempDir() + "cemrl_pearl_" + name;
  std::filesystem::remove_all(dir);
  return dir;
}

std::vector<float> allWeights(CemrlModel& model) {
  std::vector<float> out;
  auto add = [&](const nn::ParamList<float>& list) {
    for (const auto& p : list) out.insert(out.end(), p.value, p.value + p.size());
  };
  add(model.encoder().params());
  add(model.decoder().params());
  for (const auto& named : model.sac().namedParams()) add(*named.second);
  return out;
}

std::pair<int, int> key(int task, int episode) { return {task, episode}; }

std::string expectInvalid(const std::string& yaml) {
  try {
    CemrlConfig::fromText(yaml);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted:\n" << yaml;
  return "";
}

TEST(PearlConfig, DefaultIsCemrlAndShippedConfigSelectsPearl) {
  EXPECT_EQ(CemrlConfig::fromText("{}").train.context_mode, ContextMode::Cemrl);
  const CemrlConfig plain =
      CemrlConfig::fromFile(packageDir() + "/config/cheetah_stationary_vel.yaml");
  EXPECT_EQ(plain.train.context_mode, ContextMode::Cemrl);
  const CemrlConfig c =
      CemrlConfig::fromFile(packageDir() + "/config/cheetah_stationary_vel_pearl.yaml");
  EXPECT_EQ(c.train.context_mode, ContextMode::Pearl);
  EXPECT_EQ(c.encoder.num_classes, 1);
  EXPECT_EQ(c.env.trigger.mode, TriggerMode::None);
  EXPECT_EQ(c.eval.few_shot_episodes, 3);
  EXPECT_EQ(c.env.tasks.family, TaskFamily::GoalVelocity);
}

TEST(PearlConfig, RefusesMixturesNonStationaryAndUnknownModes) {
  const std::string base = "env: {trigger: {mode: none}}\ntrain: {context_mode: pearl}\n";
  EXPECT_NO_THROW(CemrlConfig::fromText(base));
  const std::string k2 = expectInvalid(base + "encoder: {num_classes: 2}\n");
  EXPECT_NE(k2.find("num_classes 1"), std::string::npos) << k2;
  // The same K = 2 is fine for CEMRL.
  EXPECT_NO_THROW(CemrlConfig::fromText("encoder: {num_classes: 2}\n"));
  const std::string ns =
      expectInvalid("env: {trigger: {mode: time}}\ntrain: {context_mode: pearl}\n");
  EXPECT_NE(ns.find("stationary"), std::string::npos) << ns;
  const std::string bad = expectInvalid("train: {context_mode: perl}\n");
  EXPECT_NE(bad.find("cemrl, pearl"), std::string::npos) << bad;
  expectInvalid(base + "ablation: {constant_z: true}\n");
  expectInvalid("train: {pearl_episodes_per_task: 0}\n");
  expectInvalid("eval: {few_shot_episodes: 0}\n");
}

TEST(PearlConfig, FewShotEvaluatorRefusesMixtures) {
  const CemrlConfig c = CemrlConfig::fromText("encoder: {num_classes: 2, hidden: [8]}\n");
  CemrlModel model(c);
  EXPECT_THROW(FewShotEvaluator(c, model), std::invalid_argument);
}

// A buffer whose state[0] names the episode, state[1] the step.
ReplayBuffer markedBuffer(const std::vector<std::pair<uint64_t, int>>& episodes_steps) {
  ReplayBuffer buffer(1000, 2, 1, 1);
  for (const auto& [episode, steps] : episodes_steps) {
    for (int k = 1; k <= steps; ++k) {
      buffer.add(episode, k, Eigen::Vector2f(float(episode), float(k)), Eigen::VectorXf::Zero(1),
                 0.5f, Eigen::Vector2f(float(episode), float(k + 1)), false);
    }
  }
  return buffer;
}

TEST(PearlContext, OnlyTheSameTaskAndOtherEpisodes) {
  // Episodes 1, 3, 4 on task 7; 2 on task 9 alone; 5 has no known task.
  const ReplayBuffer buffer = markedBuffer({{1, 5}, {2, 5}, {3, 4}, {4, 3}, {5, 5}});
  const std::unordered_map<uint64_t, int> episode_task = {{1, 7}, {2, 9}, {3, 7}, {4, 7}};
  PearlContext context;
  context.index(buffer, episode_task);
  EXPECT_EQ(context.taskOf(3), 7);
  EXPECT_EQ(context.taskOf(5), -1);
  EXPECT_EQ(context.available(7, 1), 7);
  EXPECT_EQ(context.available(9, 2), 0);
  for (int s : context.eligibleSlots()) EXPECT_EQ(context.taskOf(buffer.episode(s)), 7);
  EXPECT_EQ(context.eligibleSlots().size(), 12u);

  std::vector<int> targets;
  for (int i = 0; i < buffer.size(); ++i) targets.push_back(buffer.slot(i));
  const int T = 8;
  std::mt19937_64 rng(3);
  Eigen::MatrixXf features, mask;
  context.gather(buffer, targets, T, rng, features, mask);
  ASSERT_EQ(features.cols(), static_cast<Eigen::Index>(targets.size()) * T);
  std::set<uint64_t> seen;
  for (size_t b = 0; b < targets.size(); ++b) {
    const uint64_t own = buffer.episode(targets[b]);
    const int task = context.taskOf(own);
    for (int n = 0; n < T; ++n) {
      const auto col = features.col(b * T + n);
      if (task != 7) {
        // Alone on its task, or no task: the prior (empty context).
        EXPECT_EQ(mask(n, b), 0.0f);
        EXPECT_TRUE(col.isZero());
        continue;
      }
      ASSERT_EQ(mask(n, b), 1.0f);
      const auto from = static_cast<uint64_t>(col[0]);
      EXPECT_NE(from, own) << "context of episode " << own << " holds its own transition";
      EXPECT_EQ(episode_task.at(from), 7) << "context from another task";
      seen.insert(from);
    }
  }
  EXPECT_EQ(seen, (std::set<uint64_t>{1, 3, 4})) << "every other episode of the task is drawn";

  // Same seed, same draw; another seed, another one.
  Eigen::MatrixXf again, again_mask, other, other_mask;
  std::mt19937_64 rng_a(3), rng_b(4);
  context.gather(buffer, targets, T, rng_a, again, again_mask);
  context.gather(buffer, targets, T, rng_b, other, other_mask);
  EXPECT_EQ(again, features);
  EXPECT_NE(other, features);
}

TEST(PearlRelabel, OneZPerEpisodeFromOtherEpisodes) {
  const ReplayBuffer marked = markedBuffer({{1, 5}, {2, 5}, {3, 4}});
  ReplayBuffer buffer = marked;
  PearlContext context;
  context.index(buffer, {{1, 0}, {2, 1}, {3, 0}});
  EncoderConfig ec;
  ec.input_dim = buffer.featureDim();
  ec.hidden = {8};
  ec.context_length = 4;
  std::mt19937_64 init(1);
  GmmEncoder<float> encoder(ec, init);
  Normalizer normalizer(buffer.featureDim());
  Relabeler relabeler;
  std::mt19937_64 rng(2);
  relabeler.relabelByEpisode(buffer, encoder, normalizer, context, rng);
  for (int i = 0; i < buffer.size(); ++i) {
    const int s = buffer.slot(i);
    const int first = buffer.slot(buffer.episode(s) == 1 ? 0 : buffer.episode(s) == 2 ? 5 : 10);
    EXPECT_EQ(buffer.latents()(0, s), buffer.latents()(0, first)) << "slot " << s;
  }
  // Episode 2 is alone on its task: the prior mean (0 for class 0); the others are not.
  EXPECT_EQ(buffer.latents()(0, buffer.slot(5)), 0.0f);
  EXPECT_NE(buffer.latents()(0, buffer.slot(0)), 0.0f);
  EXPECT_NE(buffer.latents()(0, buffer.slot(0)), buffer.latents()(0, buffer.slot(10)));
}

TEST(FewShotEvaluator, PosteriorFromEarlierEpisodesOnly) {
  const CemrlConfig config = CemrlConfig::fromText(kTinyPearl);
  CemrlModel model(config);
  const int tasks = 2, per_task = 3, T = config.encoder.context_length;
  // Per (task, episode): the features of every transition, and the context it acted on.
  std::map<std::pair<int, int>, std::vector<Eigen::VectorXf>> ran;
  std::map<std::pair<int, int>, Eigen::MatrixXf> contexts, masks;
  std::map<std::pair<int, int>, Eigen::VectorXf> z;
  std::map<std::pair<int, int>, double> returns;
  auto on_episode = [&](const FewShotEpisode& e) {
    contexts[key(e.task, e.episode)] = *e.context;
    masks[key(e.task, e.episode)] = *e.mask;
    z[key(e.task, e.episode)] = e.belief->z;
    // The belief is the encoder's answer to exactly that context.
    Eigen::MatrixXf normalised = *e.context;
    model.normalizer().applyMasked(normalised, *e.mask);
    model.encoder().forward(normalised, *e.mask);
    EXPECT_EQ(model.encoder().means()(0, 0), e.belief->z[0]);
  };
  auto on_tick = [&](const FewShotTick& t) {
    const Transition& tr = *t.transition;
    Eigen::VectorXf f(2 * tr.state.size() + tr.action.size() + 1);
    f << tr.state.cast<float>(), tr.action.cast<float>(), float(tr.reward),
        tr.next_state.cast<float>();
    ran[key(t.task, t.episode)].push_back(f);
    // One posterior per episode: the policy acts on the z announced before it started.
    EXPECT_EQ(*t.policy_z, z[key(t.task, t.episode)]) << "z changed inside the episode";
    returns[key(t.task, t.episode)] += tr.reward;
  };
  FewShotEvaluator evaluator(config, model);
  const FewShotStats stats = evaluator.run(tasks, per_task, 77, on_episode, on_tick);
  ASSERT_EQ(stats.mean_return_by_episode.size(), 3u);

  auto holds = [](const std::vector<Eigen::VectorXf>& pool, const Eigen::VectorXf& col) {
    for (const auto& f : pool) {
      if (f == col) return true;
    }
    return false;
  };
  for (int j = 0; j < tasks; ++j) {
    // Episode 1: the prior (empty context, z = prior mean 0).
    EXPECT_TRUE(masks[key(j, 0)].isZero());
    EXPECT_EQ(z[key(j, 0)][0], 0.0f);
    for (int n = 1; n < per_task; ++n) {
      ASSERT_TRUE(masks[key(j, n)].isOnes());
      std::vector<Eigen::VectorXf> earlier;
      for (int m = 0; m < n; ++m) {
        earlier.insert(earlier.end(), ran[key(j, m)].begin(), ran[key(j, m)].end());
      }
      for (int k = 0; k < T; ++k) {
        const Eigen::VectorXf col = contexts[key(j, n)].col(k);
        EXPECT_TRUE(holds(earlier, col)) << "task " << j << " episode " << n << " column " << k;
        for (int m = n; m < per_task; ++m) {
          EXPECT_FALSE(holds(ran[key(j, m)], col)) << "leak of episode " << m << " into " << n;
        }
        for (int other = 0; other < tasks; ++other) {
          if (other == j) continue;
          EXPECT_FALSE(holds(ran[key(other, 0)], col)) << "another task's data";
        }
      }
      EXPECT_NE(z[key(j, n)][0], 0.0f) << "a posterior, not the prior";
    }
  }
  // The reported number is the last episode's mean return.
  double last = 0;
  for (int j = 0; j < tasks; ++j) last += returns[key(j, per_task - 1)];
  EXPECT_NEAR(stats.final_return, last / tasks, 1e-9);
  EXPECT_EQ(stats.final_return, stats.mean_return_by_episode.back());

  // Same seed, same numbers; another seed, other tasks.
  FewShotEvaluator again(config, model);
  const FewShotStats same = again.run(tasks, per_task, 77);
  EXPECT_EQ(same.mean_return_by_episode, stats.mean_return_by_episode);
  const FewShotStats other = again.run(tasks, per_task, 78);
  EXPECT_NE(other.mean_return_by_episode, stats.mean_return_by_episode);
}

TEST(PearlTrainer, SameSeedSameWeightsAndRefusesOutsideTransitions) {
  const CemrlConfig config = CemrlConfig::fromText(kTinyPearl);
  CemrlTrainer a(config, freshDir("a"));
  CemrlTrainer b(config, freshDir("b"));
  a.run();
  b.run();
  EXPECT_EQ(a.model().env_steps, 2u * 4u * 30u);
  EXPECT_EQ(allWeights(a.model()), allWeights(b.model()));
  EXPECT_EQ(a.buffer().latents(), b.buffer().latents());
  // Consecutive episodes share a task: some episode's z is a posterior, not the prior.
  EXPECT_GT(a.buffer().latents().cwiseAbs().maxCoeff(), 0.0f);
  CemrlConfig other = config;
  other.train.seed = 6;
  CemrlTrainer c(other, freshDir("c"));
  c.run();
  EXPECT_NE(allWeights(a.model()), allWeights(c.model()));
  EXPECT_THROW(a.addTransition(999, 1, Eigen::VectorXf::Zero(20), Eigen::VectorXf::Zero(6), 0.0f,
                               Eigen::VectorXf::Zero(20), false, 1.0f),
               std::logic_error);
  // The CSV gets the few-shot column in pearl mode.
  std::ifstream csv(a.outDir() + "/progress.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_NE(header.find("eval_return_few_shot"), std::string::npos);
}

TEST(PearlTrainer, ResumeContinuesExactlyWhereItStopped) {
  const CemrlConfig config = CemrlConfig::fromText(kTinyPearl);
  CemrlTrainer straight(config, freshDir("straight"));
  straight.run();
  const std::string dir = freshDir("resumed");
  {
    CemrlTrainer part(config, dir);
    part.runEpoch();
  }
  CemrlTrainer resumed(config, dir);
  resumed.resume();
  resumed.run();
  EXPECT_EQ(allWeights(resumed.model()), allWeights(straight.model()));
}

TEST(PearlTrainer, ShippedConfigTrainsOneEpochAndCemrlEvalReadsIt) {
  // The shipped config, shrunk to seconds: only sizes and counts change.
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
  const std::string dir = freshDir("shipped");
  CemrlTrainer trainer(config, dir);
  trainer.run();
  ASSERT_TRUE(std::filesystem::exists(dir + "/model.ckpt"));

  const std::string eval = siblingProgram("cemrl_eval");
  ASSERT_TRUE(std::filesystem::exists(eval)) << eval;
  int status = 0;
  const std::string out =
      runCommand(eval + " --checkpoint " + dir + "/model.ckpt --episodes 1 --no-switch 2>&1", status);
  EXPECT_EQ(status, 0) << out;
  EXPECT_NE(out.find("mean return"), std::string::npos) << out;
  EXPECT_NE(out.find("few-shot last episode"), std::string::npos) << out;
  EXPECT_NE(out.find("episode 3"), std::string::npos) << out;
}

}  // namespace
}  // namespace cemrl
