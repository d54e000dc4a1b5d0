#pragma once

#include <cstdint>
#include <optional>

namespace cemrl {

// A training setting as a function of the env steps collected (neither schedule is in
// the released code): `initial` up to `start_step`, then linear to `final` at
// `end_step`, `final` after. Unset `final`: the setting stays `initial` throughout.
// Uses:
// - SAC's target entropy (sac.target_entropy_final, sac.target_entropy_anneal_steps;
//   docs/runs/cheetah_stationary_vel_entropy_anneal_211k).
// - The critics' learning rate (sac.q_lr_final, sac.q_lr_anneal_steps;
//   docs/runs/cheetah_stationary_vel_critic_lr_502k).
struct StepSchedule {
  std::optional<double> final;  // the value from end_step on
  uint64_t start_step = 0;      // *_anneal_steps: [start, end]
  uint64_t end_step = 0;

  bool active() const { return final.has_value(); }
  // The value after env_steps steps, for a run that starts at `initial`.
  double at(double initial, uint64_t env_steps) const;
};

}  // namespace cemrl
