#pragma once

#include <cstdint>
#include <optional>

namespace cemrl {

// A training setting as a function of the env steps collected (neither schedule is in
// the released code): `initial` up to `start_step`, then linear to `final` at
// `end_step`, `final` after. Unset `final`: the setting stays `initial` throughout.
// Uses (docs/results.md):
// - SAC's target entropy (sac.target_entropy_final, sac.target_entropy_anneal_steps): on
//   cheetah-stationary-vel a target of 0 leaves the -200 return plateau at about half the
//   steps of -6, but from about 150k steps its deterministic policy gets worse while the
//   stochastic one still improves; annealing keeps the wide early exploration and ends at
//   the released target.
// - The critics' learning rate (sac.q_lr_final, sac.q_lr_anneal_steps): 1e-3 instead of
//   3e-4 reaches the released 200k return by 100k, but one training seed in three fell
//   back after 200k with it; annealed to 3e-4 over 100k-180k, that seed ended ahead of
//   both fixed rates.
struct StepSchedule {
  std::optional<double> final;  // the value from end_step on
  uint64_t start_step = 0;      // *_anneal_steps: [start, end]
  uint64_t end_step = 0;

  bool active() const { return final.has_value(); }
  // The value after env_steps steps, for a run that starts at `initial`.
  double at(double initial, uint64_t env_steps) const;
};

}  // namespace cemrl
