#pragma once

#include <cstdint>

#include "cemrl/model/sac.h"
#include "cemrl/config/cemrl_config.h"

namespace cemrl {

// SAC's settings that follow the env steps collected (StepSchedule, neither in the
// released code): the target entropy (sac.target_entropy_final) and both critics' Adam
// rate (sac.q_lr_final). Set from the step count alone, which the checkpoint keeps (Adam
// keeps no rate there), so a resumed run repeats them. Without a schedule nothing is set.
void applySacSchedules(const CemrlConfig& config, uint64_t env_steps, Sac<float>& sac);

}  // namespace cemrl
