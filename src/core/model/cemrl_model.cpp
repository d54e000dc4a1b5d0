#include "cemrl/model/cemrl_model.h"

#include <stdexcept>

namespace cemrl {

CemrlModel::CemrlModel(const CemrlConfig& config)
    : config_(config), normalizer_(config.encoder.input_dim) {
  std::mt19937_64 rng(config.train.seed ^ 0x656e636f646572ULL);  // "encoder"
  encoder_ = std::make_unique<GmmEncoder<float>>(config.encoder, rng);
  decoder_ = std::make_unique<Decoder<float>>(config.decoder, rng);
  sac_ = std::make_unique<Sac<float>>(config.sac);
}

void writeAdam(Checkpoint& ckpt, const std::string& prefix, const nn::Adam<float>& adam) {
  ckpt.putInt(prefix + ".step", adam.stepCount());
  for (size_t i = 0; i < adam.firstMoments().size(); ++i) {
    ckpt.putFloats(prefix + ".m." + std::to_string(i), adam.firstMoments()[i]);
    ckpt.putFloats(prefix + ".v." + std::to_string(i), adam.secondMoments()[i]);
  }
}

void readAdam(const Checkpoint& ckpt, const std::string& prefix, nn::Adam<float>& adam) {
  std::vector<nn::Matrix<float>> m, v;
  for (size_t i = 0; i < adam.params().size(); ++i) {
    m.push_back(ckpt.floats(prefix + ".m." + std::to_string(i)));
    v.push_back(ckpt.floats(prefix + ".v." + std::to_string(i)));
  }
  try {
    adam.setState(ckpt.integer(prefix + ".step"), m, v);
  } catch (const std::exception& e) {
    throw std::runtime_error("checkpoint '" + ckpt.source() + "': " + prefix + ": " + e.what());
  }
}

void CemrlModel::write(Checkpoint& ckpt, bool with_optimizers) const {
  ckpt.putText("config", config_.yaml);
  ckpt.putInt("meta.version", version);
  ckpt.putInt("meta.env_steps", static_cast<int64_t>(env_steps));
  ckpt.putDouble("meta.train_time", train_time);
  ckpt.putInt("meta.epoch", epoch);
  ckpt.putParams("encoder", encoder_->params());
  ckpt.putParams("decoder", decoder_->params());
  for (const auto& [name, params] : sac_->namedParams()) ckpt.putParams("sac." + name, *params);
  ckpt.putFloats("normalizer.mean", normalizer_.mean());
  ckpt.putFloats("normalizer.std", normalizer_.stddev());
  if (with_optimizers) {
    for (const auto& [name, adam] : sac_->namedOptimizers()) {
      writeAdam(ckpt, "adam.sac." + name, *adam);
    }
  }
}

std::unique_ptr<CemrlModel> CemrlModel::read(const Checkpoint& ckpt, bool with_optimizers) {
  CemrlConfig config;
  std::unique_ptr<CemrlModel> model;
  try {
    config = CemrlConfig::fromText(ckpt.text("config"));
    // The networks check what the config reader does not (e.g. encoder.prior_std > 0).
    model = std::make_unique<CemrlModel>(config);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error("checkpoint '" + ckpt.source() + "': stored config: " + e.what());
  } catch (const YAML::Exception& e) {
    throw std::runtime_error("checkpoint '" + ckpt.source() + "': stored config: " + e.what());
  }
  model->version = static_cast<uint32_t>(ckpt.integer("meta.version"));
  model->env_steps = static_cast<uint64_t>(ckpt.integer("meta.env_steps"));
  model->train_time = ckpt.real("meta.train_time");
  model->epoch = static_cast<int>(ckpt.integer("meta.epoch"));
  ckpt.getParams("encoder", model->encoder_->params());
  model->encoder_->refreshPrior();
  ckpt.getParams("decoder", model->decoder_->params());
  for (const auto& [name, params] : model->sac_->namedParams()) {
    ckpt.getParams("sac." + name, *params);
  }
  try {
    const Eigen::MatrixXf mean = ckpt.floats("normalizer.mean");
    const Eigen::MatrixXf stddev = ckpt.floats("normalizer.std");
    if (mean.cols() != 1 || stddev.cols() != 1) throw std::invalid_argument("not a vector");
    model->normalizer_.set(mean.col(0), stddev.col(0));
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error("checkpoint '" + ckpt.source() + "': normalizer: " + e.what());
  }
  if (with_optimizers) {
    for (const auto& [name, adam] : model->sac_->namedOptimizers()) {
      readAdam(ckpt, "adam.sac." + name, *adam);
    }
  }
  return model;
}

std::unique_ptr<CemrlModel> CemrlModel::load(const std::string& path) {
  return read(Checkpoint::load(path), false);
}

}  // namespace cemrl
