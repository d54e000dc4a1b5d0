#include "cemrl/env/mujoco_model.h"

#include <stdexcept>

namespace cemrl {

MujocoModel::MujocoModel(const std::string& xml_path) : path_(xml_path) {
  char error[1000] = "";
  model_ = mj_loadXML(xml_path.c_str(), nullptr, error, sizeof(error));
  if (!model_) {
    throw std::runtime_error("cannot load MuJoCo model '" + xml_path + "': " + error);
  }
}

MujocoModel::~MujocoModel() { mj_deleteModel(model_); }

int MujocoModel::jointId(const std::string& name) const {
  const int id = mj_name2id(model_, mjOBJ_JOINT, name.c_str());
  if (id < 0) throw std::invalid_argument("MuJoCo model has no joint '" + name + "'");
  return id;
}

int MujocoModel::bodyId(const std::string& name) const {
  const int id = mj_name2id(model_, mjOBJ_BODY, name.c_str());
  if (id < 0) throw std::invalid_argument("MuJoCo model has no body '" + name + "'");
  return id;
}

int MujocoModel::qposAddress(const std::string& joint) const {
  return model_->jnt_qposadr[jointId(joint)];
}

int MujocoModel::dofAddress(const std::string& joint) const {
  return model_->jnt_dofadr[jointId(joint)];
}

}  // namespace cemrl
