// The smallest config on which the whole epoch loop runs in milliseconds: tests of the
// trainer and its switches start from it and append their own lines.
#pragma once

#include <string>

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

}  // namespace cemrl
