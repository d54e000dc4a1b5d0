#include "cemrl/env/mujoco_sim.h"

#include <cmath>
#include <stdexcept>

namespace cemrl {

MujocoSim::MujocoSim(const std::string& xml_path) : model_(xml_path) {
  data_ = mj_makeData(model_.get());
  if (!data_) throw std::runtime_error("cannot allocate MuJoCo data for '" + xml_path + "'");
}

MujocoSim::~MujocoSim() { mj_deleteData(data_); }

void MujocoSim::resetData() { mj_resetData(model(), data_); }

void MujocoSim::forward() { mj_forward(model(), data_); }

int MujocoSim::warningCount() const {
  int total = 0;
  for (const mjWarningStat& w : data_->warning) total += w.number;
  return total;
}

bool MujocoSim::step(int n) {
  const int warnings_before = warningCount();
  for (int i = 0; i < n; ++i) {
    mj_step(model(), data_);
    if (warningCount() != warnings_before || !stateFinite()) return false;
  }
  return true;
}

bool MujocoSim::stateFinite() const {
  for (int i = 0; i < model()->nq; ++i) {
    if (!std::isfinite(data_->qpos[i])) return false;
  }
  for (int i = 0; i < model()->nv; ++i) {
    if (!std::isfinite(data_->qvel[i])) return false;
  }
  return true;
}

}  // namespace cemrl
