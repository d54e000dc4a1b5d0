#include "cemrl/train/sac_schedules.h"

namespace cemrl {

void applySacSchedules(const CemrlConfig& config, uint64_t env_steps, Sac<float>& sac) {
  if (config.entropy_schedule.active()) {
    sac.setTargetEntropy(static_cast<float>(
        config.entropy_schedule.at(config.sac.initialTargetEntropy(), env_steps)));
  }
  if (config.q_lr_schedule.active()) {
    const double q_lr = config.q_lr_schedule.at(config.sac.q_lr, env_steps);
    sac.q1Optimizer().setLearningRate(q_lr);
    sac.q2Optimizer().setLearningRate(q_lr);
  }
}

}  // namespace cemrl
