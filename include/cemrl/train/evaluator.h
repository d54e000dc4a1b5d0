#pragma once

#include <functional>

#include "cemrl/env/environment.h"
#include "cemrl/model/cemrl_model.h"
#include "cemrl/model/task_inference.h"

namespace cemrl {

struct EvalStats {
  int episodes = 0;
  double mean_return = 0.0;
  // Velocity tasks only (NaN otherwise):
  double velocity_error = 0.0;  // mean |v - v_goal|, ticks right after a change left out
  double settle_ticks = 0.0;    // mean ticks after a change until within tolerance
  double settled_fraction = 0.0;  // changes (and episode starts) that settled at all
  int changes = 0;              // task changes seen (episode starts count as one)
};

// What one evaluation tick looked like, for plots and the CLI's trace output.
struct EvalTick {
  int episode = 0;
  const Transition* transition = nullptr;
  const Belief* belief = nullptr;  // the belief the action was chosen on
};

// Evaluates a model zero-shot: deterministic policy, empty context at episode start,
// the belief inferred at every tick from the last T transitions, on the test tasks.
class Evaluator {
 public:
  Evaluator(const CemrlConfig& config, CemrlModel& model);

  // `switching`: the task changes inside the episode (config.eval.switching), else
  // never. Seeds are seed, seed + 1, ... per episode.
  EvalStats run(int episodes, bool switching, uint64_t seed,
                const std::function<void(const EvalTick&)>& on_tick = nullptr);

 private:
  CemrlConfig config_;
  CemrlModel& model_;
};

}  // namespace cemrl
