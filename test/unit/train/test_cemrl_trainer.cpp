// The epoch loop end to end on a tiny problem: determinism, checkpoints, resume.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cemrl/io/checkpoint.h"
#include "cemrl/nn/gemm_bf16.h"
#include "cemrl/train/cemrl_trainer.h"
#include "tiny_config.h"

namespace cemrl {
namespace {

std::string freshDir(const std::string& name) {
  const std::string dir = testing::TempDir() + "cemrl_trainer_" + name;
  std::filesystem::remove_all(dir);
  return dir;
}

// A copy of `in` without section `drop` (to build checkpoints of older layouts).
Checkpoint withoutSection(const Checkpoint& in, const std::string& drop) {
  Checkpoint out;
  for (const std::string& name : in.names()) {
    if (name == drop) continue;
    switch (in.type(name)) {
      case Checkpoint::Type::Text: out.putText(name, in.text(name)); break;
      case Checkpoint::Type::Int: out.putInt(name, in.integer(name)); break;
      case Checkpoint::Type::Double: out.putDouble(name, in.real(name)); break;
      case Checkpoint::Type::Floats: out.putFloats(name, in.floats(name)); break;
      case Checkpoint::Type::Bytes: out.putBytes(name, in.bytes(name)); break;
    }
  }
  return out;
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

TEST(CemrlTrainer, SameSeedSameWeights) {
  const CemrlConfig config = CemrlConfig::fromText(kTinyConfig);
  CemrlTrainer a(config, freshDir("a"));
  CemrlTrainer b(config, freshDir("b"));
  a.run();
  b.run();
  EXPECT_EQ(a.model().env_steps, 160u);
  EXPECT_EQ(allWeights(a.model()), allWeights(b.model()));
  CemrlConfig other = config;
  other.train.seed = 6;
  CemrlTrainer c(other, freshDir("c"));
  c.run();
  EXPECT_NE(allWeights(a.model()), allWeights(c.model()));
}

// train.next_z: same (the default) gives SAC's targets the transition's own z, next the
// next transition's: the encoder learns the same (the data of the first epoch does not
// depend on it), SAC does not.
TEST(CemrlTrainer, NextZSameChangesOnlyWhatSacLearns) {
  EXPECT_TRUE(CemrlConfig::fromText("").train.same_next_z);
  EXPECT_THROW(CemrlConfig::fromText("train: {next_z: previous}\n"), std::invalid_argument);
  std::string next_text = kTinyConfig;
  const std::string key = "sac_batch_size: 32}";
  next_text.replace(next_text.find(key), key.size(), "sac_batch_size: 32, next_z: next}");
  CemrlConfig next = CemrlConfig::fromText(next_text), same = CemrlConfig::fromText(kTinyConfig);
  ASSERT_FALSE(next.train.same_next_z);
  next.train.epochs = same.train.epochs = 1;
  CemrlTrainer a(next, freshDir("next_z_next"));
  CemrlTrainer b(same, freshDir("next_z_same"));
  a.run();
  b.run();
  auto flat = [](const nn::ParamList<float>& list) {
    std::vector<float> out;
    for (const auto& p : list) out.insert(out.end(), p.value, p.value + p.size());
    return out;
  };
  EXPECT_EQ(flat(a.model().encoder().params()), flat(b.model().encoder().params()));
  EXPECT_NE(allWeights(a.model()), allWeights(b.model()));
}

// sac.threads changes the speed only: a run with 2 gives the weights of a run with 1,
// and a run may resume with other threads (the override is not part of the config).
TEST(CemrlTrainer, UpdateThreadsChangeNoResult) {
  // Reconstruction batches of 160 windows x T 4: past the encoder's split threshold.
  std::string text = kTinyConfig;
  const std::string small_batch = "batch_size: 32, max_steps";
  text.replace(text.find(small_batch), small_batch.size(), "batch_size: 160, max_steps");
  CemrlConfig config = CemrlConfig::fromText(text);
  EXPECT_EQ(config.train.threads, 1);
  const std::string one_dir = freshDir("threads1");
  CemrlTrainer one(config, one_dir);
  one.run();
  config.setThreads(2);
  CemrlTrainer two(config, freshDir("threads2"));
  two.run();
  EXPECT_EQ(two.model().sac().threads(), 2);
  EXPECT_EQ(two.model().encoder().threads(), 2);
  EXPECT_EQ(allWeights(one.model()), allWeights(two.model()));

  config.train.epochs = 3;
  CemrlTrainer resumed(config, one_dir);
  resumed.resume();
  EXPECT_EQ(resumed.model().sac().threads(), 2);
  EXPECT_EQ(resumed.model().encoder().threads(), 2);
  config.setThreads(1);
  CemrlTrainer straight(config, freshDir("threads3"));
  straight.run();
  resumed.run();
  EXPECT_EQ(allWeights(resumed.model()), allWeights(straight.model()));
}

TEST(CemrlTrainer, WritesCheckpointsThatLoadAndCsv) {
  const CemrlConfig config = CemrlConfig::fromText(kTinyConfig);
  const std::string dir = freshDir("files");
  CemrlTrainer trainer(config, dir);
  trainer.run();
  for (const char* f : {"checkpoint.ckpt", "model.ckpt", "progress.csv", "config.yaml"}) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + f)) << f;
  }
  // The buffer is inside the checkpoint (one rename commits it with the rest).
  EXPECT_FALSE(std::filesystem::exists(dir + "/buffer.snapshot"));
  EXPECT_TRUE(Checkpoint::load(dir + "/checkpoint.ckpt").has("trainer.buffer"));
  auto loaded = CemrlModel::load(dir + "/model.ckpt");
  EXPECT_EQ(allWeights(*loaded), allWeights(trainer.model()));
  EXPECT_EQ(loaded->version, 2u);
  EXPECT_EQ(loaded->env_steps, 160u);
  EXPECT_EQ(loaded->normalizer().mean(), trainer.model().normalizer().mean());
  std::ifstream csv(dir + "/progress.csv");
  int lines = 0;
  for (std::string line; std::getline(csv, line);) ++lines;
  EXPECT_EQ(lines, 3) << "header and one row per epoch";
}

// Options taken out because they did not help: a config that names one is an error that
// says so, never a silently different run.
TEST(CemrlTrainer, RemovedOptionsAreRefusedByName) {
  for (const auto& [section, key] : std::vector<std::pair<std::string, std::string>>{
           {"train", "n_step: 1"},
           {"train", "reward_centering: false"},
           {"train", "deterministic_collect_episodes: 0"},
           {"train", "deterministic_collect_until_steps: 0"},
           {"sac", "critic_layer_norm: false"},
           {"encoder", "previous_reward: true"}}) {
    const std::string name = section + "." + key.substr(0, key.find(':'));
    try {
      CemrlConfig::fromText(tinyConfigWith(section, key));
      ADD_FAILURE() << name << " was accepted";
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(name + " was removed"), std::string::npos) << what;
    }
  }
}

// progress.csv of a run: column name -> the values of its rows, in order.
std::map<std::string, std::vector<std::string>> readCsv(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream header(line);
  for (std::string name; std::getline(header, name, ',');) names.push_back(name);
  std::map<std::string, std::vector<std::string>> columns;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string value;
    for (const std::string& name : names) {
      std::getline(row, value, ',');
      columns[name].push_back(value);
    }
  }
  return columns;
}

// kTinyConfig with z held at 0: the acting input is [s; 0], which the stored transitions
// give back.
CemrlConfig tinyConstantZConfig() {
  return CemrlConfig::fromText(std::string(kTinyConfig) + "ablation: {constant_z: true}\n");
}

// The collection of epoch 1 of a run of `config` (tinyConstantZConfig's ablation): per
// collection episode in order, the largest |stored action - the policy's mean action|.
std::vector<float> collectedDistanceFromTheMeanAction(const CemrlConfig& config,
                                                      const std::string& name) {
  // Not run: its policy is the one epoch 1 of `a` collects with.
  CemrlTrainer untrained(config, freshDir(name + "_init"));
  CemrlTrainer a(config, freshDir(name));
  a.runEpoch();
  const ReplayBuffer& buffer = a.buffer();
  EXPECT_EQ(buffer.size(), config.train.collect_episodes * config.env.episode_length);
  std::mt19937_64 rng(0);
  Eigen::MatrixXf in = Eigen::MatrixXf::Zero(buffer.obsDim() + 1, 1);
  std::vector<float> worst;
  for (int i = 0; i < buffer.size(); ++i) {
    const int slot = buffer.slot(i);
    if (i == 0 || buffer.episode(slot) != buffer.episode(buffer.slot(i - 1))) {
      worst.push_back(0.0f);
    }
    in.topRows(buffer.obsDim()) = buffer.states().col(slot);
    const Eigen::VectorXf mean = untrained.model().sac().act(in, true, rng);
    worst.back() =
        std::max(worst.back(), (buffer.actions().col(slot) - mean).cwiseAbs().maxCoeff());
  }
  return worst;
}

// Collection explores: every episode acts with samples of the policy, never its mean.
TEST(CemrlTrainer, CollectionEpisodesActWithSamples) {
  CemrlConfig config = tinyConstantZConfig();
  config.train.collect_episodes = 3;
  const std::vector<float> worst = collectedDistanceFromTheMeanAction(config, "collect_samples");
  ASSERT_EQ(worst.size(), 3u);
  for (float w : worst) EXPECT_GT(w, 1e-2f);
}

TEST(CemrlTrainer, DirectionRunsLogWhetherTheirClassesSeparate) {
  CemrlConfig config = tinyDirectionConfig();
  config.eval.episodes = 3;
  const std::string dir = freshDir("direction_classes");
  CemrlTrainer trainer(config, dir);
  trainer.run();
  auto columns = readCsv(dir + "/progress.csv");
  ASSERT_EQ(columns["epoch"].size(), 2u);
  for (const char* name : {"eval_class_accuracy_switch", "eval_classes_separated_switch",
                           "eval_class_accuracy_fixed", "eval_classes_separated_fixed"}) {
    ASSERT_EQ(columns.count(name), 1u) << name;
  }
  for (std::size_t i = 0; i < 2; ++i) {
    // Two classes: the likeliest class of a direction has at least half of its ticks.
    const double accuracy = std::stod(columns["eval_class_accuracy_switch"][i]);
    EXPECT_GE(accuracy, 0.5);
    EXPECT_LE(accuracy, 1.0);
    const std::string separated = columns["eval_classes_separated_switch"][i];
    EXPECT_TRUE(separated == "0" || separated == "1") << "flips: both directions met";
  }

  // A run whose progress.csv has other columns (another build's) is not resumed: its
  // rows would not line up with the header.
  const std::string old_dir = freshDir("other_columns");
  CemrlConfig three = config;
  three.train.epochs = 3;
  {
    CemrlTrainer first(three, old_dir);
    first.runEpoch();
  }
  {
    std::ifstream in(old_dir + "/progress.csv");
    std::stringstream kept;
    for (std::string line; std::getline(in, line);) kept << line.substr(0, line.rfind(',')) << "\n";
    in.close();
    std::ofstream(old_dir + "/progress.csv") << kept.str();
  }
  try {
    CemrlTrainer(three, old_dir).resume();
    ADD_FAILURE() << "resumed with a progress.csv of other columns";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("other columns"), std::string::npos) << e.what();
  }

  // Velocity runs keep the columns they always had.
  const std::string velocity_dir = freshDir("velocity_columns");
  CemrlTrainer velocity(CemrlConfig::fromText(kTinyConfig), velocity_dir);
  velocity.runEpoch();
  const auto velocity_columns = readCsv(velocity_dir + "/progress.csv");
  EXPECT_EQ(velocity_columns.count("eval_return_switch"), 1u);
  EXPECT_EQ(velocity_columns.count("eval_class_accuracy_switch"), 0u);
}

TEST(CemrlTrainer, KeepsEveryEpochsModelFromTheChosenEpoch) {
  CemrlConfig config = CemrlConfig::fromText(kTinyConfig);
  config.train.epochs = 3;
  const std::string dir = freshDir("keep_models");
  CemrlTrainer trainer(config, dir);
  trainer.keepModelsFrom(2);
  std::vector<std::vector<float>> weights;
  trainer.run([&](const EpochLog&) { weights.push_back(allWeights(trainer.model())); });
  ASSERT_EQ(weights.size(), 3u);
  EXPECT_FALSE(std::filesystem::exists(dir + "/models/model_1.ckpt"));
  for (int epoch : {2, 3}) {
    auto kept = CemrlModel::load(dir + "/models/model_" + std::to_string(epoch) + ".ckpt");
    EXPECT_EQ(kept->epoch, epoch);
    EXPECT_EQ(allWeights(*kept), weights[epoch - 1]) << "epoch " << epoch << "'s own weights";
  }
  EXPECT_NE(weights[1], weights[2]);
  EXPECT_EQ(allWeights(*CemrlModel::load(dir + "/model.ckpt")), weights[2]);
}

TEST(CemrlTrainer, ResumeContinuesExactlyWhereItStopped) {
  CemrlConfig config = CemrlConfig::fromText(kTinyConfig);
  CemrlTrainer straight(config, freshDir("straight"));
  straight.run();

  const std::string dir = freshDir("resumed");
  CemrlConfig first_half = config;
  {
    CemrlTrainer part(config, dir);
    part.runEpoch();
    part.saveCheckpoint();
  }
  CemrlTrainer resumed(config, dir);
  resumed.resume();
  EXPECT_EQ(resumed.epoch(), 1);
  resumed.run();
  EXPECT_EQ(resumed.epoch(), 2);
  EXPECT_EQ(resumed.model().env_steps, straight.model().env_steps);
  EXPECT_EQ(allWeights(resumed.model()), allWeights(straight.model()));
}

TEST(CemrlConfig, PrecisionIsFp32OrBf16) {
  EXPECT_EQ(CemrlConfig::fromText("").train.precision, nn::Precision::Fp32);
  EXPECT_EQ(CemrlConfig::fromText("train: {precision: fp32}\n").train.precision,
            nn::Precision::Fp32);
  EXPECT_EQ(CemrlConfig::fromText("train: {precision: bf16}\n").train.precision,
            nn::Precision::Bf16);
  for (const char* bad : {"fp16", "BF16", "bfloat16", "''", "1"}) {
    try {
      CemrlConfig::fromText(std::string("train: {precision: ") + bad + "}\n");
      ADD_FAILURE() << "accepted precision " << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("train.precision must be fp32 or bf16"),
                std::string::npos)
          << e.what();
    }
  }
}

// train.precision bf16: the ELBO steps and SAC updates round their products' operands to
// bf16. The run is as deterministic as an fp32 one, with 1 or 2 update threads (TaskPair
// hands its worker the caller's precision: otherwise one critic and one half of the
// encoder's columns would stay fp32 with 2 threads), and it learns other weights than fp32.
TEST(CemrlTrainer, Bf16RunsAreDeterministicAndDifferFromFp32) {
  // Reconstruction batches of 160 windows x T 4: past the encoder's split threshold.
  std::string text = tinyConfigWith("train", "precision: bf16");
  const std::string small_batch = "batch_size: 32, max_steps";
  text.replace(text.find(small_batch), small_batch.size(), "batch_size: 160, max_steps");
  CemrlConfig bf16 = CemrlConfig::fromText(text);
  ASSERT_EQ(bf16.train.precision, nn::Precision::Bf16);
  CemrlConfig fp32 = bf16;
  fp32.train.precision = nn::Precision::Fp32;
  CemrlTrainer a(bf16, freshDir("bf16_a"));
  CemrlTrainer b(bf16, freshDir("bf16_b"));
  a.run();
  b.run();
  // The scopes end with the updates: this thread is back at the default.
  EXPECT_EQ(nn::gemmPrecision(), nn::Precision::Fp32);
  EXPECT_EQ(allWeights(a.model()), allWeights(b.model()));
  bf16.setThreads(2);
  CemrlTrainer two(bf16, freshDir("bf16_two"));
  two.run();
  EXPECT_EQ(allWeights(two.model()), allWeights(a.model()));
  CemrlTrainer f(fp32, freshDir("bf16_fp32"));
  f.run();
  EXPECT_EQ(f.model().env_steps, a.model().env_steps);
  EXPECT_NE(allWeights(f.model()), allWeights(a.model()));
}

TEST(CemrlTrainer, Bf16ResumeContinuesExactlyWhereItStopped) {
  CemrlConfig config = CemrlConfig::fromText(tinyConfigWith("train", "precision: bf16"));
  ASSERT_EQ(config.train.precision, nn::Precision::Bf16);
  CemrlTrainer straight(config, freshDir("bf16_straight"));
  straight.run();

  const std::string dir = freshDir("bf16_resumed");
  {
    CemrlTrainer part(config, dir);
    part.runEpoch();
    part.saveCheckpoint();
  }
  CemrlTrainer resumed(config, dir);
  resumed.resume();
  EXPECT_EQ(resumed.epoch(), 1);
  resumed.run();
  EXPECT_EQ(resumed.epoch(), 2);
  EXPECT_EQ(resumed.model().env_steps, straight.model().env_steps);
  EXPECT_EQ(allWeights(resumed.model()), allWeights(straight.model()));
  // The precision is part of the config the checkpoint stores: an fp32 config does not
  // continue a bf16 run.
  EXPECT_THROW(CemrlTrainer(CemrlConfig::fromText(kTinyConfig), dir).resume(), std::runtime_error);
}

TEST(CemrlTrainer, ResumeRefusesOtherConfigsAndMissingFiles) {
  const CemrlConfig config = CemrlConfig::fromText(kTinyConfig);
  const std::string dir = freshDir("refuse");
  EXPECT_THROW(CemrlTrainer(config, dir).resume(), std::runtime_error);
  {
    CemrlTrainer t(config, dir);
    t.runEpoch();
  }
  CemrlConfig other = CemrlConfig::fromText(std::string(kTinyConfig) + "\n# changed\n");
  other.yaml += "x";
  EXPECT_THROW(CemrlTrainer(other, dir).resume(), std::runtime_error);
  // A checkpoint without its buffer: refused.
  const std::string path = dir + "/checkpoint.ckpt";
  withoutSection(Checkpoint::load(path), "trainer.buffer").save(path);
  try {
    CemrlTrainer(config, dir).resume();
    ADD_FAILURE() << "resumed without a replay buffer";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("holds no replay buffer"), std::string::npos) << e.what();
  }
}

// Where an epoch's wall clock goes: each part in the log and in progress.csv's last
// columns, none negative, together no more than the epoch.
TEST(CemrlTrainer, EpochSecondsArePartsOfTheEpoch) {
  const CemrlConfig config = CemrlConfig::fromText(kTinyConfig);
  const std::string dir = freshDir("epoch_seconds");
  CemrlTrainer trainer(config, dir);
  std::vector<EpochLog> logs;
  trainer.run([&](const EpochLog& log) { logs.push_back(log); });
  const char* const names[] = {"collect_s", "reconstruction_s", "relabel_s",
                               "sac_s",     "eval_s",           "checkpoint_s"};
  ASSERT_EQ(logs.size(), 2u);
  for (const EpochLog& log : logs) {
    const EpochSeconds& t = log.seconds;
    const double parts[] = {t.collect, t.reconstruction, t.relabel, t.sac, t.eval, t.checkpoint};
    double sum = 0;
    for (int i = 0; i < 6; ++i) {
      // The tiny run does each part, so each takes some time.
      EXPECT_GT(parts[i], 0.0) << names[i];
      sum += parts[i];
    }
    EXPECT_LE(sum, log.epoch_seconds);
  }
  auto columns = readCsv(dir + "/progress.csv");
  // Appended after every other column: readers of the older columns find them unmoved.
  std::ifstream in(dir + "/progress.csv");
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.substr(header.size() - 62),
            "collect_s,reconstruction_s,relabel_s,sac_s,eval_s,checkpoint_s");
  double previous_wall = 0;
  for (std::size_t row = 0; row < 2; ++row) {
    double sum = 0;
    for (const char* name : names) {
      ASSERT_EQ(columns[name].size(), 2u) << name;
      const double v = std::stod(columns[name][row]);
      EXPECT_GE(v, 0.0) << name;
      sum += v;
    }
    const double wall = std::stod(columns["wall_time_s"][row]);
    // Six significant digits each: a little slack for the rounding.
    EXPECT_LE(sum, wall - previous_wall + 1e-3) << "row " << row;
    previous_wall = wall;
  }
  // From outside (the trainer node): the collection seconds it reports, nothing else.
  CemrlTrainer outside(config, freshDir("epoch_seconds_outside"));
  const EpochLog log = outside.update(0.0, 0.25);
  EXPECT_EQ(log.seconds.collect, 0.25);
  EXPECT_EQ(log.seconds.reconstruction, 0.0) << "an empty buffer: no learning";
  EXPECT_GE(log.epoch_seconds, 0.25 + log.seconds.eval + log.seconds.checkpoint);
}

TEST(CemrlConfig, ShippedConfigsLoad) {
  for (const char* name : {"cheetah_non_stationary_vel", "cheetah_stationary_vel",
                           "cheetah_non_stationary_dir", "cheetah_stationary_dir"}) {
    const CemrlConfig c = CemrlConfig::fromFile(packageDir() + "/config/" + name + ".yaml");
    EXPECT_EQ(c.encoder.context_length, 10) << name;
    EXPECT_EQ(c.train.threads, 2) << name;
    EXPECT_EQ(c.sac.threads, 2) << name;
    EXPECT_EQ(c.encoder.threads, 2) << name;
    EXPECT_EQ(c.encoder.num_classes,
              c.env.tasks.family == TaskFamily::GoalDirection ? 2 : 1) << name;
  }
}

TEST(CemrlConfig, RejectsUnknownSectionsAndKeys) {
  EXPECT_THROW(CemrlConfig::fromText(std::string(kTinyConfig) + "trainer: {}\n"),
               std::invalid_argument);
  EXPECT_THROW(CemrlConfig::fromText("encoder: {hiden: [3]}\n"), std::invalid_argument);
  EXPECT_THROW(CemrlConfig::fromText("sac: {gamma: 2}\n"), std::invalid_argument);
  EXPECT_THROW(CemrlConfig::fromText("train: {threads: 3}\n"), std::invalid_argument);
  for (const char* bad : {"encoder: {variance_floor: 0}\n", "encoder: {variance_floor: -1e-3}\n",
                          "encoder: {variance_floor: .nan}\n", "encoder: {variance_floor: 0.3}\n",
                          "encoder: {prior_std: 0}\n", "encoder: {prior_std: .inf}\n"}) {
    EXPECT_THROW(CemrlConfig::fromText(bad), std::invalid_argument) << bad;
  }
  EXPECT_FLOAT_EQ(CemrlConfig::fromText("encoder: {variance_floor: 1e-3}\n").encoder.variance_floor,
                  1e-3f);
  EXPECT_THROW(CemrlConfig::fromText("sac: {threads: 2}\n"), std::invalid_argument);
  EXPECT_EQ(CemrlConfig::fromText("train: {threads: 2}\n").encoder.threads, 2);
  const CemrlConfig c = CemrlConfig::fromText("env: {tasks: {family: goal_direction}}\n"
                                               "encoder: {num_classes: 2}\n");
  EXPECT_EQ(c.encoder.input_dim, 47);
  EXPECT_EQ(c.sac.obs_dim, 20);
  EXPECT_EQ(c.decoder.state_dims, 20);
}

const char* kMixedTasks = "env: {episode_length: 30, trigger: {mode: time, min_interval_steps: 8, "
                          "max_interval_steps: 12}, tasks: {base_tasks: [goal_velocity, rollover, "
                          "stand_up], num_train: 3, num_test: 2}}\n";

// reconstruction.class_supervision: every collected transition carries its base task (the
// family's place in base_tasks, also after a time trigger switched the task inside the
// episode), transitions from outside get theirs from the task name, and the labelled
// run learns otherwise as the plain one does, deterministically.
TEST(CemrlTrainer, ClassSupervisionLabelsEveryTransitionWithItsBaseTask) {
  const std::string text = std::string(kMixedTasks) + R"(
encoder: {hidden: [16], context_length: 4, num_classes: 3}
decoder: {hidden: [16]}
reconstruction: {batch_size: 32, max_steps: 30, eval_interval: 10, patience: 20, class_supervision: true}
sac: {hidden: [16, 16]}
train: {epochs: 2, seed: 5, buffer_capacity: 1000, collect_episodes: 2, sac_steps: 20, sac_batch_size: 32}
eval: {episodes: 1, episode_length: 30}
)";
  const CemrlConfig config = CemrlConfig::fromText(text);
  ASSERT_TRUE(config.reconstruction.class_supervision);
  CemrlTrainer a(config, freshDir("labels_a"));
  a.runEpoch();
  const ReplayBuffer& buffer = a.buffer();
  ASSERT_EQ(buffer.size(), 60);
  std::set<int> seen;
  for (int i = 0; i < buffer.size(); ++i) {
    const int base = buffer.baseTask(buffer.slot(i));
    seen.insert(base);
    // The stored task parameter tells the base task apart: stand-up 0, rollover +-1,
    // goal velocities in [0.5, 3] other than 1.
    const float p = buffer.taskParam(buffer.slot(i));
    if (p == 0.0f) {
      EXPECT_EQ(base, 2) << "slot " << i;
    } else if (p == -1.0f) {
      EXPECT_EQ(base, 1) << "slot " << i;
    } else if (p != 1.0f) {
      EXPECT_EQ(base, 0) << "slot " << i;
    }
  }
  EXPECT_GE(seen.size(), 2u);
  EXPECT_EQ(seen.count(-1), 0u) << "collected transitions are all labelled";

  const Eigen::VectorXf s = Eigen::VectorXf::Zero(20), act = Eigen::VectorXf::Zero(6);
  a.addTransition(9001, 1, s, act, 0.0f, s, false, 0.0f, "stand_up");
  a.addTransition(9001, 2, s, act, 0.0f, s, false, 1.0f, "rollover");
  a.addTransition(9001, 3, s, act, 0.0f, s, false, 2.0f, "goal_direction");  // not a base task
  a.addTransition(9001, 4, s, act, 0.0f, s, false, 2.0f, "no_such_task");
  a.addTransition(9001, 5, s, act, 0.0f, s, false, 2.0f);
  const int n = buffer.size();
  EXPECT_EQ(buffer.baseTask(buffer.slot(n - 5)), 2);
  EXPECT_EQ(buffer.baseTask(buffer.slot(n - 4)), 1);
  for (int i = n - 3; i < n; ++i) EXPECT_EQ(buffer.baseTask(buffer.slot(i)), -1);

  CemrlTrainer b(config, freshDir("labels_b"));
  b.runEpoch();
  CemrlTrainer c(config, freshDir("labels_c"));
  c.runEpoch();
  EXPECT_EQ(allWeights(b.model()), allWeights(c.model()));
}

TEST(CemrlConfig, ClassSupervisionNeedsOneClassPerBaseTask) {
  const std::string mixed = kMixedTasks;
  EXPECT_NO_THROW(CemrlConfig::fromText(
      mixed + "encoder: {num_classes: 3}\nreconstruction: {class_supervision: true, "
              "class_loss_weight: 0.5}\n"));
  for (const std::string& bad :
       {mixed + "encoder: {num_classes: 2}\nreconstruction: {class_supervision: true}\n",
        std::string("encoder: {num_classes: 1}\nreconstruction: {class_supervision: true}\n"),
        mixed + "encoder: {num_classes: 3}\nreconstruction: {class_loss_weight: -1}\n"}) {
    try {
      CemrlConfig::fromText(bad);
      ADD_FAILURE() << "accepted:\n" << bad;
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("reconstruction.class_"), std::string::npos) << what;
    }
  }
}

}  // namespace
}  // namespace cemrl
