// Environment steps per second in-process, next to a bare mj_step loop on the same
// model in the same run: the ratio is the cost of our environment layer (observation,
// reward, triggers, divergence checks) on top of the physics.
#include <chrono>
#include <cstdio>
#include <random>

#include "cemrl/env/environment.h"

namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int main(int argc, char** argv) {
  const int steps = argc > 1 ? std::atoi(argv[1]) : 100000;
  cemrl::EnvConfig config;  // cheetah-non-stationary-vel defaults, 800-step episodes
  cemrl::Environment env(config);
  std::mt19937_64 rng(0);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<Eigen::VectorXd> actions(1024, Eigen::VectorXd(env.actionDim()));
  for (auto& a : actions) {
    for (int i = 0; i < a.size(); ++i) a[i] = uniform(rng);
  }

  double best_env = 0.0, best_raw = 0.0;
  for (int round = 0; round < 3; ++round) {
    env.reset(round);
    auto start = std::chrono::steady_clock::now();
    for (int k = 0; k < steps; ++k) {
      env.step(actions[k % actions.size()]);
      if (env.episodeOver()) env.reset(k);
    }
    best_env = std::max(best_env, steps / secondsSince(start));

    // Bare physics: the same model, frame skip and controls, nothing else.
    const mjModel* m = env.sim().model();
    mjData* d = mj_makeData(m);
    mj_resetData(m, d);
    start = std::chrono::steady_clock::now();
    for (int k = 0; k < steps; ++k) {
      const auto& a = actions[k % actions.size()];
      for (int i = 0; i < m->nu; ++i) d->ctrl[i] = a[i];
      for (int s = 0; s < config.frame_skip; ++s) mj_step(m, d);
      if ((k + 1) % config.episode_length == 0) mj_resetData(m, d);
    }
    best_raw = std::max(best_raw, steps / secondsSince(start));
    mj_deleteData(d);
  }
  std::printf("env steps/s (in-process Environment::step, frame skip %d): %.0f\n",
              config.frame_skip, best_env);
  std::printf("bare mj_step loop, same model and controls:             %.0f\n", best_raw);
  std::printf("ratio env / bare: %.3f  (best of 3 rounds of %d steps)\n", best_env / best_raw,
              steps);
  return 0;
}
