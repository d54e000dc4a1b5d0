#pragma once

#include <string>

#include <mujoco/mujoco.h>

namespace cemrl {

// One MuJoCo model (mjModel) without a simulation state (no mjData): what the robot
// classes find their joints and bodies in, and what EnvSpec reads dimensions and limits
// from without building a simulation. Lookups by name throw std::invalid_argument
// naming the missing element, so a model that does not fit the robot code fails loudly.
class MujocoModel {
 public:
  // Throws std::runtime_error with MuJoCo's message when the file cannot be loaded.
  explicit MujocoModel(const std::string& xml_path);
  ~MujocoModel();
  MujocoModel(const MujocoModel&) = delete;
  MujocoModel& operator=(const MujocoModel&) = delete;

  const mjModel* get() const { return model_; }
  const std::string& path() const { return path_; }
  int jointId(const std::string& name) const;
  int bodyId(const std::string& name) const;
  int qposAddress(const std::string& joint) const;
  int dofAddress(const std::string& joint) const;

 private:
  std::string path_;
  mjModel* model_ = nullptr;
};

}  // namespace cemrl
