// A real learning signal in CI time: on cheetah data from a few goal velocities, the
// encoder trained by the ELBO alone (no labels) must order the velocities by z, and on
// data from both directions its z must tell them apart; with base-task labels the
// mixture's classes must name the base tasks of cheetah-mixed-tasks.
#include <algorithm>
#include <cstdio>
#include <utility>
#include <numeric>

#include <gtest/gtest.h>

#include "cemrl/env/environment.h"
#include "cemrl/model/cemrl_model.h"
#include "cemrl/nn/random.h"
#include "cemrl/train/reconstruction_trainer.h"
#include "cemrl/train/relabeler.h"

namespace cemrl {
namespace {

std::vector<double> ranks(const std::vector<double>& v) {
  std::vector<int> order(v.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return v[a] < v[b]; });
  std::vector<double> r(v.size());
  for (size_t i = 0; i < order.size(); ++i) r[order[i]] = static_cast<double>(i);
  return r;
}

double spearman(const std::vector<double>& a, const std::vector<double>& b) {
  const auto ra = ranks(a), rb = ranks(b);
  const double n = static_cast<double>(a.size());
  double d2 = 0;
  for (size_t i = 0; i < a.size(); ++i) d2 += (ra[i] - rb[i]) * (ra[i] - rb[i]);
  return 1.0 - 6.0 * d2 / (n * (n * n - 1.0));
}

// `repeats` rounds of one episode per task, uniform random actions; each transition's
// task parameter is its task's first parameter, its base task the family's place in the
// config's base tasks. Episodes are numbered from first_episode on.
void collectRandom(Environment& env, const std::vector<Task>& tasks, int repeats,
                   std::mt19937_64& rng, ReplayBuffer& buffer, uint64_t first_episode = 1) {
  uint64_t episode = first_episode - 1;
  Eigen::VectorXd action(env.actionDim());
  for (int repeat = 0; repeat < repeats; ++repeat) {
    for (const Task& task : tasks) {
      env.reset(++episode, task);
      while (!env.episodeOver()) {
        for (int i = 0; i < action.size(); ++i) action[i] = nn::uniform(rng, -1, 1);
        const Transition& t = env.step(action);
        buffer.add(episode, t.step, t.state.cast<float>(), t.action.cast<float>(),
                   static_cast<float>(t.reward), t.next_state.cast<float>(), t.done,
                   static_cast<float>(task.params[0]), env.config().tasks.baseTaskIndex(task.family));
      }
    }
  }
}

// Small nets, a short window and a fast schedule: what learning checks can afford.
EncoderConfig smallEncoder(int input_dim, int num_classes) {
  EncoderConfig c;
  c.input_dim = input_dim;
  c.hidden = {64, 64};
  c.context_length = 5;
  c.num_classes = num_classes;
  return c;
}

DecoderConfig smallDecoder(const ReplayBuffer& buffer) {
  DecoderConfig c;
  c.obs_dim = c.state_dims = buffer.obsDim();
  c.action_dim = buffer.actionDim();
  c.hidden = {64, 64};
  return c;
}

ReconstructionConfig fastReconstruction(int max_steps) {
  ReconstructionConfig c;
  c.batch_size = 128;
  c.max_steps = max_steps;
  c.lr = 1e-3;
  return c;
}

TEST(EncoderLearning, ZOrdersGoalVelocities) {
  EnvConfig ec;
  ec.episode_length = 100;
  ec.trigger.mode = TriggerMode::None;
  Environment env(ec);
  const std::vector<double> goals = {0.5, 1.0, 1.5, 2.0, 2.5, 3.0};
  ReplayBuffer buffer(20000, env.observationDim(), env.actionDim(), 1);
  std::mt19937_64 rng(1);
  std::vector<Task> tasks;
  for (double goal : goals) tasks.push_back(goalVelocityTask(goal));
  collectRandom(env, tasks, 4, rng, buffer);
  Normalizer normalizer(buffer.featureDim());
  normalizer.fit(buffer);

  std::mt19937_64 init(2);
  GmmEncoder<float> encoder(smallEncoder(buffer.featureDim(), 1), init);
  Decoder<float> decoder(smallDecoder(buffer), init);
  ReconstructionTrainer trainer(fastReconstruction(1500), encoder, decoder);
  const ReconstructionStats stats = trainer.train(buffer, normalizer, rng);
  EXPECT_GT(stats.steps, 200);

  Relabeler().relabel(buffer, encoder, normalizer);
  std::vector<double> mean_z(goals.size(), 0.0), count(goals.size(), 0.0);
  for (int i = 0; i < buffer.size(); ++i) {
    const int s = buffer.slot(i);
    if (buffer.step(s) < 6) continue;  // full windows only
    const size_t g = std::find(goals.begin(), goals.end(), buffer.taskParam(s)) - goals.begin();
    mean_z[g] += buffer.latents()(0, s);
    count[g] += 1;
  }
  for (size_t g = 0; g < goals.size(); ++g) mean_z[g] /= count[g];
  const double rho = spearman(mean_z, goals);
  std::printf("%d ELBO steps (early stop %d); mean z per goal:", stats.steps, stats.stopped_early);
  for (double z : mean_z) std::printf(" %.3f", z);
  std::printf("; Spearman %.3f\n", rho);
  // z may order the velocities either way round: the sign of the code is arbitrary.
  EXPECT_GE(std::abs(rho), 0.9) << "rank correlation " << rho;
}

// What the class checks below read off an encoder trained by the ELBO alone: for every
// full window of the buffer its slot, most likely class and that class's z.
struct ClassStudyResult {
  ReconstructionStats stats;
  std::vector<int> slots, classes;
  std::vector<float> z;
};

// The most likely class and its z for every full window of `buffer`.
void classifyWindows(GmmEncoder<float>& encoder, const Normalizer& normalizer,
                     const ReplayBuffer& buffer, ClassStudyResult& result) {
  result.slots.clear();
  result.classes.clear();
  result.z.clear();
  const int full_window = encoder.config().context_length + 1;  // steps before a full window
  for (int i = 0; i < buffer.size(); ++i) {
    if (buffer.step(buffer.slot(i)) >= full_window) result.slots.push_back(buffer.slot(i));
  }
  Eigen::MatrixXf contexts, mask;
  buffer.gatherContexts(result.slots, encoder.config().context_length, contexts, mask);
  normalizer.applyMasked(contexts, mask);
  encoder.forward(contexts, mask);
  for (size_t b = 0; b < result.slots.size(); ++b) {
    const int k = encoder.mostLikelyClass(static_cast<Eigen::Index>(b));
    result.classes.push_back(k);
    result.z.push_back(encoder.means()(k, static_cast<Eigen::Index>(b)));
  }
}

// KL weights of the shipped direction config (alpha_KL = beta_KL = 1e-2) unless given,
// prior N(k, 0.5^2), small nets as above, early stopping on as in training.
struct KlWeights {
  double alpha = 1e-2, beta = 1e-2;
  bool class_supervision = false;
  double class_loss_weight = 1.0;
};

// The windows classified are `buffer`'s own, or those of `held_out` (new episodes).
ClassStudyResult trainClassStudy(const ReplayBuffer& buffer, int num_classes, int max_steps,
                                 int seed, std::mt19937_64& rng, KlWeights kl = {},
                                 const ReplayBuffer* held_out = nullptr) {
  Normalizer normalizer(buffer.featureDim());
  normalizer.fit(buffer);
  std::mt19937_64 init(seed + 1);
  GmmEncoder<float> encoder(smallEncoder(buffer.featureDim(), num_classes), init);
  Decoder<float> decoder(smallDecoder(buffer), init);
  ReconstructionConfig rc = fastReconstruction(max_steps);
  rc.alpha_kl = kl.alpha;
  rc.beta_kl = kl.beta;
  rc.class_supervision = kl.class_supervision;
  rc.class_loss_weight = kl.class_loss_weight;
  ReconstructionTrainer trainer(rc, encoder, decoder);
  ClassStudyResult result;
  result.stats = trainer.train(buffer, normalizer, rng);
  classifyWindows(encoder, normalizer, held_out ? *held_out : buffer, result);
  return result;
}

// Shares of the backward and of the forward windows whose most likely class is 0.
std::pair<double, double> classZeroShares(const ReplayBuffer& buffer, const ClassStudyResult& r) {
  double class0[2] = {0, 0}, count[2] = {0, 0};
  for (size_t b = 0; b < r.slots.size(); ++b) {
    const int forward = buffer.taskParam(r.slots[b]) > 0;
    class0[forward] += r.classes[b] == 0;
    count[forward] += 1;
  }
  return {class0[0] / count[0], class0[1] / count[1]};
}

// How well the z the policy acts on (the most likely class's) tells the directions of
// r's windows apart: the accuracy of the best threshold on z, 0.5 = not at all. Classes
// that take one direction each put z near their prior means 0 and 1, so this also counts
// them; a single class can still separate the directions by z alone.
double zThresholdAccuracy(const ReplayBuffer& buffer, const ClassStudyResult& r) {
  std::vector<std::pair<float, int>> z_dir;
  double total_forward = 0;
  for (size_t b = 0; b < r.slots.size(); ++b) {
    const int forward = buffer.taskParam(r.slots[b]) > 0;
    total_forward += forward;
    z_dir.emplace_back(r.z[b], forward);
  }
  std::sort(z_dir.begin(), z_dir.end());
  double forward_below = 0, best = 0.5;
  const double n = static_cast<double>(z_dir.size());
  for (size_t i = 0; i <= z_dir.size(); ++i) {
    const double acc = (static_cast<double>(i) - forward_below + total_forward - forward_below) / n;
    best = std::max({best, acc, 1.0 - acc});
    if (i < z_dir.size()) forward_below += z_dir[i].second;
  }
  return best;
}

// The direction family's learning check in CI time: from random-action episodes of both
// directions and the ELBO alone (no labels), the z the policy acts on must tell the
// directions of new episodes apart (best threshold accuracy >= 0.9). Which class takes
// which direction, or whether both share one class, is left to the encoder.
TEST(EncoderLearning, BeliefTellsDirectionsApart) {
  EnvConfig ec;
  ec.episode_length = 100;
  ec.trigger.mode = TriggerMode::None;
  ec.tasks.family = TaskFamily::GoalDirection;
  Environment env(ec);
  const std::vector<Task> tasks = {goalDirectionTask(-1.0), goalDirectionTask(1.0)};
  std::mt19937_64 rng(1);
  ReplayBuffer train(2 * 100 * 60, env.observationDim(), env.actionDim(), 1);
  collectRandom(env, tasks, 60, rng, train);
  ReplayBuffer test(2 * 100 * 10, env.observationDim(), env.actionDim(), 1);
  collectRandom(env, tasks, 10, rng, test, 1001);

  // KL weights of the shipped direction config.
  const ClassStudyResult r = trainClassStudy(train, 2, 6000, 1, rng, KlWeights{}, &test);
  const auto [back0, fwd0] = classZeroShares(test, r);
  const double accuracy = zThresholdAccuracy(test, r);
  std::printf("%d ELBO steps; new episodes: class 0 backward %.0f %%, forward %.0f %%; z "
              "threshold accuracy %.2f\n",
              r.stats.steps, 100 * back0, 100 * fwd0, accuracy);
  EXPECT_GE(accuracy, 0.9);
}

// cheetah-mixed-tasks' base tasks (K = 3): goal velocity 1.5 and 2.5 m/s, rollover
// forward and backward, stand-up (twice, so each base task has a third of the episodes).
EnvConfig mixedTaskEnv(int episode_length) {
  EnvConfig ec;
  ec.episode_length = episode_length;
  ec.trigger.mode = TriggerMode::None;
  ec.tasks.family = TaskFamily::GoalVelocity;
  ec.tasks.base_tasks = {TaskFamily::GoalVelocity, TaskFamily::Rollover, TaskFamily::StandUp};
  return ec;
}

const std::vector<Task> kMixedStudyTasks = {goalVelocityTask(1.5), goalVelocityTask(2.5),
                                            rolloverTask(1.0),     rolloverTask(-1.0),
                                            standUpTask(),         standUpTask()};

// reconstruction.class_supervision, a real learning check in CI time: trained on random-
// action episodes of the three base tasks with their base-task labels, the belief's most
// likely class must name the base task of new episodes (no labels at inference) for
// >= 90 % of each base task's full windows.
TEST(EncoderLearning, ClassSupervisionSeparatesMixedBaseTasks) {
  Environment env(mixedTaskEnv(60));
  const std::vector<Task>& tasks = kMixedStudyTasks;
  std::mt19937_64 rng(4);
  ReplayBuffer train(static_cast<int>(tasks.size()) * 60 * 20, env.observationDim(),
                     env.actionDim(), 1);
  collectRandom(env, tasks, 20, rng, train);
  ReplayBuffer test(static_cast<int>(tasks.size()) * 60 * 3, env.observationDim(),
                    env.actionDim(), 1);
  collectRandom(env, tasks, 3, rng, test, 1001);

  const ClassStudyResult r =
      trainClassStudy(train, 3, 1500, 4, rng, KlWeights{1e-2, 1e-2, true}, &test);
  std::printf("%d ELBO steps, class cross-entropy %.3f\n", r.stats.steps, r.stats.kl_y);
  double right[3] = {}, count[3] = {};
  for (size_t b = 0; b < r.slots.size(); ++b) {
    const int base = test.baseTask(r.slots[b]);
    right[base] += r.classes[b] == base;
    count[base] += 1;
  }
  std::printf("windows on their base task's class: goal velocity %.0f %%, rollover %.0f %%, "
              "stand-up %.0f %%\n",
              100 * right[0] / count[0], 100 * right[1] / count[1], 100 * right[2] / count[2]);
  for (int base = 0; base < 3; ++base) {
    ASSERT_GT(count[base], 0);
    EXPECT_GE(right[base] / count[base], 0.9)
        << "base task " << base << ": " << right[base] << " of " << count[base] << " windows";
  }
}

}  // namespace
}  // namespace cemrl
