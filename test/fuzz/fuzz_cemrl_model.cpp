// libFuzzer target: CemrlModel::read, what the inference and policy nodes, cemrl_eval
// and resume run on a checkpoint file (the stored YAML config rebuilt into networks,
// then every tensor, the normaliser and, with optimisers, the Adam states), followed by
// what a node does first with a loaded model: one belief from the prior and one action.
//
// Input: one flag byte (bit 0: read with optimiser states, as resume does), then a
// checkpoint image whose container is fixed up (fuzz::sealCheckpoint), so that the
// model reader itself is fuzzed; fuzz_checkpoint covers the container checks.
// Seeds: model.ckpt / checkpoint.ckpt of tiny configs (scripts/fuzz.sh seeds).
#include <new>
#include <random>
#include <stdexcept>
#include <string>

#include "cemrl/model/cemrl_model.h"
#include "cemrl/model/task_inference.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const bool with_optimizers = data[0] & 1;
  const std::vector<uint8_t> image = fuzz::sealCheckpoint(data + 1, size - 1);
  static const std::string path = fuzz::scratchPath("model.ckpt");
  fuzz::writeFile(path, image.data(), image.size());

  std::unique_ptr<cemrl::CemrlModel> model;
  try {
    model = cemrl::CemrlModel::read(cemrl::Checkpoint::load(path), with_optimizers);
  } catch (const std::runtime_error&) {
    return 0;  // documented refusal (YAML errors are std::runtime_error too)
  } catch (const std::invalid_argument& e) {
    // CemrlModel::read documents std::runtime_error naming the file: anything else is a
    // finding (regressions/fuzz_cemrl_model/config_prior_std_negative).
    std::fprintf(stderr, "std::invalid_argument escaped CemrlModel::read: %s\n", e.what());
    FUZZ_CHECK(false);
  }
  FUZZ_CHECK(model != nullptr);

  // First use by a node: the belief from an empty context, an action on (obs, z).
  const cemrl::CemrlConfig& config = model->config();
  const int obs = static_cast<int>(config.sac.obs_dim);
  const int act = static_cast<int>(config.sac.action_dim);
  cemrl::TaskInference inference(model->encoder(), model->normalizer(), obs, act);
  const cemrl::Belief& belief = inference.infer();
  FUZZ_CHECK(belief.most_likely_class >= 0 &&
             belief.most_likely_class < config.encoder.num_classes);
  FUZZ_CHECK(belief.z.size() == config.encoder.latent_dim);
  Eigen::MatrixXf obs_z = Eigen::MatrixXf::Zero(obs + config.encoder.latent_dim, 1);
  obs_z.bottomRows(config.encoder.latent_dim) = belief.z;
  std::mt19937_64 rng(1);
  const auto& action = model->sac().act(obs_z, true, rng);
  FUZZ_CHECK(action.rows() == act && action.cols() == 1);
  // One observed transition, then the belief again (the encoder on a real context).
  const Eigen::VectorXf s = Eigen::VectorXf::Zero(obs), a = Eigen::VectorXf::Zero(act);
  inference.observe(s, a, 0.0f, s);
  const cemrl::Belief& again = inference.infer();
  FUZZ_CHECK(again.most_likely_class >= 0 && again.most_likely_class < config.encoder.num_classes);
  return 0;
}
