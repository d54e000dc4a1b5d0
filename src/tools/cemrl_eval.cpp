// cemrl_eval --checkpoint <file> [--episodes N] [--no-switch] [--seed S] [--trace csv]
// Zero-shot evaluation of a trained agent on the test tasks of its config.
#include <cstdio>
#include <fstream>

#include <CLI/CLI.hpp>

#include "cemrl/train/evaluator.h"

namespace {

int run(int argc, char** argv) {
  CLI::App app{"Evaluate a CEMRL checkpoint: deterministic policy, online task inference."};
  std::string checkpoint, trace_path;
  int episodes = 5;
  bool no_switch = false;
  uint64_t seed = 1000000;
  app.add_option("--checkpoint", checkpoint, "model.ckpt or checkpoint.ckpt")->required();
  app.add_option("--episodes", episodes, "episodes on test tasks")->check(CLI::PositiveNumber);
  app.add_flag("--no-switch", no_switch, "keep the task fixed inside each episode");
  app.add_option("--seed", seed, "seed of the first episode (then +1 per episode)");
  app.add_option("--trace", trace_path, "write every tick (goal, velocity, reward, belief) to this CSV");
  CLI11_PARSE(app, argc, argv);

  try {
    auto model = cemrl::CemrlModel::load(checkpoint);
    cemrl::Evaluator evaluator(model->config(), *model);
    std::ofstream trace;
    if (!trace_path.empty()) {
      trace.open(trace_path);
      if (!trace) throw std::runtime_error("cannot write '" + trace_path + "'");
      trace << "episode,step,time,task_param,forward_velocity,reward,most_likely_class,z0,z0_var";
      for (int k = 0; k < model->config().encoder.num_classes; ++k) trace << ",p" << k;
      trace << "\n";
    }
    auto on_tick = [&](const cemrl::EvalTick& tick) {
      if (!trace.is_open()) return;
      const auto& t = *tick.transition;
      const auto& b = *tick.belief;
      trace << tick.episode << ',' << t.step << ',' << t.time << ',' << t.task.params[0] << ','
            << t.forward_velocity << ',' << t.reward << ',' << b.most_likely_class << ','
            << b.z[0] << ',' << b.z_variance[0];
      for (int k = 0; k < b.class_probs.size(); ++k) trace << ',' << b.class_probs[k];
      trace << '\n';
    };
    const cemrl::EvalStats s = evaluator.run(episodes, !no_switch, seed, on_tick);
    std::printf("checkpoint %s (version %u, %lu env steps, epoch %d)\n", checkpoint.c_str(),
                model->version, static_cast<unsigned long>(model->env_steps), model->epoch);
    std::printf("%d episodes of %d steps, %s: mean return %.1f\n", s.episodes,
                model->config().eval.episode_length > 0 ? model->config().eval.episode_length
                                                        : model->config().env.episode_length,
                no_switch ? "task fixed per episode" : "task switches inside episodes",
                s.mean_return);
    if (model->config().env.tasks.family == cemrl::TaskFamily::GoalVelocity) {
      std::printf("velocity error after settling %.3f m/s; %d goals, %.0f%% reached within "
                  "%.1f m/s after %.1f ticks on average\n",
                  s.velocity_error, s.changes, 100 * s.settled_fraction,
                  model->config().eval.tolerance, s.settle_ticks);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cemrl_eval: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // Setting up the options can throw too (bad_alloc, CLI11's own errors): nothing may
  // escape main, where it would end the program without a message.
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cemrl_eval: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "cemrl_eval: unknown error\n");
  }
  return 1;
}
