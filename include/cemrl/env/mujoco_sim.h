#pragma once

#include <string>

#include <mujoco/mujoco.h>

#include "cemrl/env/mujoco_model.h"

namespace cemrl {

// Owns one MuJoCo model and its data: the simulation. The name lookups are the model's
// (MujocoModel), which the robot classes are built from.
class MujocoSim {
 public:
  // Throws std::runtime_error with MuJoCo's message when the file cannot be loaded.
  explicit MujocoSim(const std::string& xml_path);
  ~MujocoSim();
  MujocoSim(const MujocoSim&) = delete;
  MujocoSim& operator=(const MujocoSim&) = delete;

  const mjModel* model() const { return model_.get(); }
  const MujocoModel& mujocoModel() const { return model_; }
  mjData* data() { return data_; }
  const mjData* data() const { return data_; }

  int jointId(const std::string& name) const { return model_.jointId(name); }
  int bodyId(const std::string& name) const { return model_.bodyId(name); }
  int qposAddress(const std::string& joint) const { return model_.qposAddress(joint); }
  int dofAddress(const std::string& joint) const { return model_.dofAddress(joint); }

  // Back to the model's reference configuration, warnings cleared.
  void resetData();
  void forward();
  // n physics steps. False when the simulation diverged: a MuJoCo warning was raised
  // (MuJoCo then resets its state on its own) or qpos/qvel are no longer finite.
  bool step(int n);
  bool stateFinite() const;
  double timestep() const { return model()->opt.timestep; }

 private:
  int warningCount() const;

  MujocoModel model_;
  mjData* data_ = nullptr;
};

}  // namespace cemrl
