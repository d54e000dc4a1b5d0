#pragma once

#include <string>

#include <mujoco/mujoco.h>

namespace cemrl {

// Owns one MuJoCo model and its data. Lookups by name throw std::invalid_argument
// naming the missing element, so a model that does not fit the robot code fails loudly.
class MujocoSim {
 public:
  // Throws std::runtime_error with MuJoCo's message when the file cannot be loaded.
  explicit MujocoSim(const std::string& xml_path);
  ~MujocoSim();
  MujocoSim(const MujocoSim&) = delete;
  MujocoSim& operator=(const MujocoSim&) = delete;

  const mjModel* model() const { return model_; }
  mjData* data() { return data_; }
  const mjData* data() const { return data_; }

  int jointId(const std::string& name) const;
  int bodyId(const std::string& name) const;
  int qposAddress(const std::string& joint) const;
  int dofAddress(const std::string& joint) const;

  // Back to the model's reference configuration, warnings cleared.
  void resetData();
  void forward();
  // n physics steps. False when the simulation diverged: a MuJoCo warning was raised
  // (MuJoCo then resets its state on its own) or qpos/qvel are no longer finite.
  bool step(int n);
  bool stateFinite() const;
  double timestep() const { return model_->opt.timestep; }

 private:
  int warningCount() const;

  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
};

}  // namespace cemrl
