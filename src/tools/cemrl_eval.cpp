// cemrl_eval --checkpoint <file> [--episodes N] [--no-switch | --env-trigger] [--seed S] [--trace csv]
//            [--ablation config|none|noise|constant|all] [--z-noise-std 5]
//            [--few-shot-episodes N] [--stochastic] [--tasks test|train]
// Zero-shot evaluation of a trained agent on the test tasks of its config. --ablation
// replaces the z the policy sees at evaluation time (paper 7.2); `all` evaluates the
// normal encoder, z noise and constant z on the same episodes and prints the drops.
// A checkpoint trained in pearl mode (train.context_mode: pearl) also gets PEARL's
// few-shot protocol on --episodes test tasks: N episodes per task, the posterior of each
// from the earlier ones, the last reported (next to the zero-shot numbers above it).
// --stochastic acts with samples of the policy (as collection does) in the zero-shot runs.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <vector>

#include <CLI/CLI.hpp>

#include "guarded_main.h"

#include "cemrl/train/evaluator.h"
#include "cemrl/train/few_shot_evaluator.h"

namespace {

struct Variant {
  std::string label;
  cemrl::LatentAblationConfig ablation;
};

std::vector<Variant> variants(const std::string& which, const cemrl::CemrlConfig& config,
                              double noise_std) {
  cemrl::LatentAblationConfig none, noise, constant;
  none.seed = noise.seed = constant.seed = config.ablation.seed;
  noise.z_noise_std = noise_std;
  constant.constant_z = true;
  if (which == "config") return {{"as configured (" + config.ablation.describe() + ")", config.ablation}};
  if (which == "none") return {{"normal encoder", none}};
  if (which == "noise") return {{noise.describe(), noise}};
  if (which == "constant") return {{constant.describe(), constant}};
  return {{"normal encoder", none}, {noise.describe(), noise}, {constant.describe(), constant}};
}

int run(int argc, char** argv) {
  CLI::App app{"Evaluate a CEMRL checkpoint: deterministic policy, online task inference."};
  std::string checkpoint, trace_path, ablation = "config";
  int episodes = 5;
  bool no_switch = false;
  uint64_t seed = cemrl::kDefaultEvalSeed;
  double noise_std = 5.0;
  int few_shot_episodes = 0;
  app.add_option("--checkpoint", checkpoint, "model.ckpt or checkpoint.ckpt")->required();
  app.add_option("--episodes", episodes, "episodes (on the test tasks unless --tasks train)")
      ->check(CLI::PositiveNumber);
  bool env_trigger = false;
  auto* fixed = app.add_flag("--no-switch", no_switch, "keep the task fixed inside each episode");
  app.add_flag("--env-trigger", env_trigger,
               "change the task by the config's env.trigger, as in training (the "
               "continual-direction landmark), instead of eval.switching")
      ->excludes(fixed);
  app.add_option("--seed", seed,
                 "seed of the first episode (then +1 per episode); below 2^63 minus the "
                 "episodes: --tasks train sets bit 63 of every episode seed, so that no "
                 "selection episode is a test episode");
  app.add_option("--trace", trace_path, "write every tick (goal, velocity, reward, belief) to this CSV");
  app.add_option("--ablation", ablation,
                 "the z the policy sees: config (the checkpoint's ablation section), none "
                 "(the encoder's), noise (plus N(0, std^2)), constant (0), or all three "
                 "side by side with the drop against the encoder's")
      ->check(CLI::IsMember({"config", "none", "noise", "constant", "all"}));
  app.add_option("--z-noise-std", noise_std, "std of the noise ablation (paper: 5)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--few-shot-episodes", few_shot_episodes,
                 "pearl-mode checkpoints: episodes per test task in the few-shot protocol "
                 "(default: the config's eval.few_shot_episodes)")
      ->check(CLI::PositiveNumber);
  bool stochastic = false;
  std::string tasks = "test";
  app.add_option("--tasks", tasks,
                 "the task set episodes draw from: test, or train to pick a model on "
                 "episodes the test report does not share (scripts/select_model.sh)")
      ->check(CLI::IsMember({"test", "train"}));
  app.add_flag("--stochastic", stochastic,
               "act with samples of the policy, as in collection, instead of its mean "
               "(zero-shot runs; seeded by --seed)");
  CLI11_PARSE(app, argc, argv);

  // Errors propagate to guardedMain, which prints them and exits with status 1.
  // The seed range first: a refused --seed should not wait for the checkpoint to load.
  cemrl::checkEpisodeSeeds(seed, episodes);
  auto model = cemrl::CemrlModel::load(checkpoint);
  const cemrl::CemrlConfig& config = model->config();
  const int K = config.encoder.num_classes;
  std::ofstream trace;
  if (!trace_path.empty()) {
    trace.open(trace_path);
    if (!trace) throw std::runtime_error("cannot write '" + trace_path + "'");
    trace << "episode,step,time,task_param,forward_velocity,reward,most_likely_class,z0,z0_var";
    for (int k = 0; k < K; ++k) trace << ",p" << k;
    trace << ",task_family,policy_z0";
    if (ablation == "all") trace << ",ablation";
    trace << "\n";
  }
  std::string variant_label;
  auto on_tick = [&](const cemrl::EvalTick& tick) {
    if (!trace.is_open()) return;
    const auto& t = *tick.transition;
    const auto& b = *tick.belief;
    trace << tick.episode << ',' << t.step << ',' << t.time << ',' << t.task.params[0] << ','
          << t.forward_velocity << ',' << t.reward << ',' << b.most_likely_class << ','
          << b.z[0] << ',' << b.z_variance[0];
    for (int k = 0; k < b.class_probs.size(); ++k) trace << ',' << b.class_probs[k];
    trace << ',' << t.task.name() << ',' << (*tick.policy_z)[0];
    // Quoted: a label can hold a comma ("z noise N(0, 5^2)"), which would split the field.
    if (ablation == "all") trace << ",\"" << variant_label << '"';
    trace << '\n';
  };

  std::printf("checkpoint %s (version %u, %lu env steps, epoch %d)\n", checkpoint.c_str(),
              model->version, static_cast<unsigned long>(model->env_steps), model->epoch);
  std::printf("%d episodes of %d steps, %s\n", episodes,
              config.eval.episode_length > 0 ? config.eval.episode_length
                                             : config.env.episode_length,
              no_switch     ? "task fixed per episode"
              : env_trigger ? ("task changed by the env's trigger (" +
                               cemrl::toString(config.env.trigger.mode) + ")").c_str()
                            : "task switches inside episodes");
  if (stochastic) std::printf("stochastic policy: actions sampled, not its mean\n");
  // The seeds in the output: a reported number names the episodes it was measured on.
  if (tasks == "train") {
    std::printf("on the training tasks, episode seeds (%llu + e) + 2^63, e = 0..%d: no test "
                "episode's\n",
                static_cast<unsigned long long>(seed), episodes - 1);
  } else {
    std::printf("on the test tasks, episode seeds %llu + e, e = 0..%d\n",
                static_cast<unsigned long long>(seed), episodes - 1);
  }
  const bool velocity = config.env.tasks.includes(cemrl::TaskFamily::GoalVelocity);
  double reference = std::nan("");
  for (const Variant& v : variants(ablation, config, noise_std)) {
    cemrl::Evaluator evaluator(config, *model);
    evaluator.setAblation(v.ablation);
    evaluator.setStochastic(stochastic);
    evaluator.setTaskSplit(tasks == "train" ? cemrl::TaskSplit::Train : cemrl::TaskSplit::Test);
    variant_label = v.ablation.describe();
    // The same seeds for every variant: the drop compares like with like.
    const cemrl::EvalStats s =
        env_trigger ? evaluator.run(episodes, config.env.trigger, seed, on_tick)
                    : evaluator.run(episodes, !no_switch, seed, on_tick);
    if (std::isnan(reference)) reference = s.mean_return;
    std::printf("%-28s mean return %9.1f", v.label.c_str(), s.mean_return);
    if (ablation == "all" && !v.ablation.active()) std::printf("  (reference)");
    if (ablation == "all" && v.ablation.active()) {
      std::printf("  drop %8.1f (%.0f%% of |reference|)", reference - s.mean_return,
                  100.0 * (reference - s.mean_return) / std::abs(reference));
    }
    std::printf("\n");
    if (velocity) {
      std::printf("  velocity error after settling %.3f m/s; %d goals, %.0f%% reached within "
                  "%.1f m/s after %.1f ticks on average; %.1f%% of the ticks after settling "
                  "within it\n",
                  s.velocity_error, s.changes, 100 * s.settled_fraction, config.eval.tolerance,
                  s.settle_ticks, 100 * s.within_fraction);
    }
    if (!s.directions.empty()) {
      std::printf("  classes after settling:");
      for (std::size_t i = 0; i < s.directions.size(); ++i) {
        std::printf("%s direction %+g on class %d (%.1f%%)", i ? "," : "", s.directions[i],
                    s.direction_class[i], 100 * s.direction_class_share[i]);
      }
      std::printf("; %.1f%% of the ticks on their direction's class; %s\n",
                  100 * s.class_accuracy,
                  s.directions.size() < 2   ? "one direction only"
                  : s.classes_separated ? "classes separated"
                                        : "classes merged");
    }
    if (config.env.tasks.mixed()) {
      for (const auto& b : s.base_tasks) {
        std::printf("  %-14s %6ld ticks, reward/tick %7.3f, most likely class:",
                    cemrl::toString(b.family).c_str(), b.ticks, b.mean_reward);
        for (int k = 0; k < K; ++k) {
          std::printf(" %3.0f%%", b.ticks ? 100.0 * b.most_likely_class[k] / b.ticks : 0.0);
        }
        std::printf("\n");
      }
    }
  }
  if (config.train.context_mode == cemrl::ContextMode::Pearl && tasks == "train") {
    // The few-shot protocol runs on the test tasks with test seeds: in a selection run
    // it would put test episodes into the choice.
    std::printf("few-shot (PEARL protocol): test tasks only, not run with --tasks train\n");
  } else if (config.train.context_mode == cemrl::ContextMode::Pearl) {
    const int n = few_shot_episodes > 0 ? few_shot_episodes : config.eval.few_shot_episodes;
    // Its episodes are seed ... seed + episodes * n - 1, all test episodes.
    cemrl::checkEpisodeSeeds(seed, static_cast<long long>(episodes) * n);
    cemrl::FewShotEvaluator few_shot(config, *model);
    const cemrl::FewShotStats s = few_shot.run(episodes, n, seed);
    std::printf(
        "few-shot (PEARL protocol, pearl mode): %d test tasks x %d episodes, "
        "posterior from the earlier episodes of the task\n",
        s.tasks, n);
    std::printf("  mean return by episode:");
    for (double r : s.mean_return_by_episode) std::printf(" %9.1f", r);
    std::printf("\n%-28s mean return %9.1f  (episode %d, reported as PEARL does)\n",
                "few-shot last episode", s.final_return, n);
    if (velocity) {
      std::printf("  velocity error over the last episode %.3f m/s\n", s.final_velocity_error);
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return cemrl::tools::guardedMain("cemrl_eval", run, argc, argv);
}
