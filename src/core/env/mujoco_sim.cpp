#include "cemrl/env/mujoco_sim.h"

#include <cmath>
#include <stdexcept>

namespace cemrl {

MujocoSim::MujocoSim(const std::string& xml_path) {
  char error[1000] = "";
  model_ = mj_loadXML(xml_path.c_str(), nullptr, error, sizeof(error));
  if (!model_) {
    throw std::runtime_error("cannot load MuJoCo model '" + xml_path + "': " + error);
  }
  data_ = mj_makeData(model_);
  if (!data_) {
    mj_deleteModel(model_);
    throw std::runtime_error("cannot allocate MuJoCo data for '" + xml_path + "'");
  }
}

MujocoSim::~MujocoSim() {
  mj_deleteData(data_);
  mj_deleteModel(model_);
}

int MujocoSim::jointId(const std::string& name) const {
  const int id = mj_name2id(model_, mjOBJ_JOINT, name.c_str());
  if (id < 0) throw std::invalid_argument("MuJoCo model has no joint '" + name + "'");
  return id;
}

int MujocoSim::bodyId(const std::string& name) const {
  const int id = mj_name2id(model_, mjOBJ_BODY, name.c_str());
  if (id < 0) throw std::invalid_argument("MuJoCo model has no body '" + name + "'");
  return id;
}

int MujocoSim::qposAddress(const std::string& joint) const {
  return model_->jnt_qposadr[jointId(joint)];
}

int MujocoSim::dofAddress(const std::string& joint) const {
  return model_->jnt_dofadr[jointId(joint)];
}

void MujocoSim::resetData() { mj_resetData(model_, data_); }

void MujocoSim::forward() { mj_forward(model_, data_); }

int MujocoSim::warningCount() const {
  int total = 0;
  for (const mjWarningStat& w : data_->warning) total += w.number;
  return total;
}

bool MujocoSim::step(int n) {
  const int warnings_before = warningCount();
  for (int i = 0; i < n; ++i) {
    mj_step(model_, data_);
    if (warningCount() != warnings_before || !stateFinite()) return false;
  }
  return true;
}

bool MujocoSim::stateFinite() const {
  for (int i = 0; i < model_->nq; ++i) {
    if (!std::isfinite(data_->qpos[i])) return false;
  }
  for (int i = 0; i < model_->nv; ++i) {
    if (!std::isfinite(data_->qvel[i])) return false;
  }
  return true;
}

}  // namespace cemrl
