// The smallest config on which the whole epoch loop runs in milliseconds: tests of the
// trainer and its switches start from it and append their own lines.
#pragma once

#include <string>

#include "cemrl/config/cemrl_config.h"

namespace cemrl {

inline const char* const kTinyConfig = R"(
env:
  episode_length: 40
  trigger: {mode: time, min_interval_steps: 10, max_interval_steps: 20}
encoder: {hidden: [16], context_length: 4}
decoder: {hidden: [16]}
reconstruction: {batch_size: 32, max_steps: 30, eval_interval: 10, patience: 20}
sac: {hidden: [16, 16]}
train: {epochs: 2, seed: 5, buffer_capacity: 1000, collect_episodes: 2, sac_steps: 20, sac_batch_size: 32}
eval: {episodes: 1, episode_length: 30}
)";

// kTinyConfig with `keys` ("name: value, ...") added to its one-line `section: {...}`.
inline std::string tinyConfigWith(const std::string& section, const std::string& keys) {
  std::string text = kTinyConfig;
  const std::string open = section + ": {";
  text.replace(text.find(open), open.size(), open + keys + ", ");
  return text;
}

// kTinyConfig on the direction task with two classes, and evaluation episodes of 60
// steps that flip the direction every 15-25 steps and settle after 3: every episode
// meets both directions past their settling.
inline CemrlConfig tinyDirectionConfig() {
  std::string text = tinyConfigWith("encoder", "num_classes: 2");
  text.replace(text.find("env:\n"), 5, "env:\n  tasks: {family: goal_direction}\n");
  CemrlConfig config = CemrlConfig::fromText(text);
  config.eval.episode_length = 60;
  config.eval.exclude_after_change = 3;
  config.eval.switching.min_interval_steps = 15;
  config.eval.switching.max_interval_steps = 25;
  return config;
}

}  // namespace cemrl
