#include "cemrl/config/step_schedule.h"

namespace cemrl {

double StepSchedule::at(double initial, uint64_t env_steps) const {
  if (!final || env_steps <= start_step) return initial;
  if (env_steps >= end_step) return *final;
  const double progress = static_cast<double>(env_steps - start_step) /
                          static_cast<double>(end_step - start_step);
  return initial + progress * (*final - initial);
}

}  // namespace cemrl
