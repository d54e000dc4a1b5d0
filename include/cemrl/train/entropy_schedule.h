#pragma once

#include <cstdint>
#include <optional>

namespace cemrl {

// SAC's target entropy as a function of the env steps collected (not in the released
// code, which keeps -|A|): `initial` up to `start_step`, then linear to `final` at
// `end_step`, `final` after. Why: on cheetah-stationary-vel a target of 0 leaves the
// -200 return plateau at about half the steps of -6, but from about 150k steps its
// deterministic policy gets worse while the stochastic one still improves; annealing
// keeps the wide early exploration and ends at the released target (docs/results.md).
// Unset `final`: the target stays `initial` throughout.
struct EntropySchedule {
  std::optional<double> final;  // sac.target_entropy_final
  uint64_t start_step = 0;      // sac.target_entropy_anneal_steps: [start, end]
  uint64_t end_step = 0;

  bool active() const { return final.has_value(); }
  // The target after env_steps steps, for a run that starts at `initial`.
  double at(double initial, uint64_t env_steps) const;
};

}  // namespace cemrl
