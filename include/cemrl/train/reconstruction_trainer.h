#pragma once

#include <memory>
#include <random>
#include <vector>

#include "cemrl/config/reconstruction_config.h"
#include "cemrl/data/normalizer.h"
#include "cemrl/data/replay_buffer.h"
#include "cemrl/model/decoder.h"
#include "cemrl/model/elbo.h"
#include "cemrl/model/gmm_encoder.h"
#include "cemrl/nn/adam.h"
#include "cemrl/train/pearl_context.h"

namespace cemrl {

struct ReconstructionStats {
  int steps = 0;
  bool stopped_early = false;
  double train_loss = 0;       // mean over the last eval interval
  double validation_loss = 0;  // best
  double state_loss = 0, reward_loss = 0, kl_z = 0, kl_y = 0;
  double state_weight = 1, reward_weight = 1;
};

// Trains encoder and decoder jointly by minimising -ELBO on batches of buffer
// transitions with their contexts (paper Sec. 5.3-5.5). A fixed share of the episodes
// (by a hash of the episode id, so the split is stable as the buffer grows) is held out
// for validation; training stops after `patience` steps without a better validation
// loss and restores the best parameters. The state and reward terms are re-weighted
// every `reweight_interval` steps so that each contributes equally.
class ReconstructionTrainer {
 public:
  ReconstructionTrainer(const ReconstructionConfig& config, GmmEncoder<float>& encoder,
                        Decoder<float>& decoder);

  ReconstructionStats train(const ReplayBuffer& buffer, const Normalizer& normalizer,
                            std::mt19937_64& rng);
  nn::Adam<float>& optimizer() { return adam_; }
  double stateWeight() const { return w_state_; }
  double rewardWeight() const { return w_reward_; }
  void setWeights(double w_state, double w_reward) {
    w_state_ = w_state;
    w_reward_ = w_reward;
  }
  static bool isValidationEpisode(uint64_t episode, double fraction);
  // Pearl mode: contexts come from `context` (other episodes of the target's task, see
  // PearlContext) instead of the target's last T transitions, and targets are drawn
  // from its eligible slots. nullptr: the CEMRL windows. Borrowed; index it before train.
  void setPearlContext(const PearlContext* context) { pearl_ = context; }

 private:
  ElboTerms batchLoss(const ReplayBuffer& buffer, const Normalizer& normalizer,
                      const std::vector<int>& slots, std::mt19937_64& rng, bool with_gradients);
  enum class Split { Train, Validation, All };
  bool splitAvailable(const ReplayBuffer& buffer, bool validation) const;
  void sampleSplit(const ReplayBuffer& buffer, Split split, int count, std::mt19937_64& rng,
                   std::vector<int>& slots) const;

  ReconstructionConfig config_;
  const PearlContext* pearl_ = nullptr;
  GmmEncoder<float>& encoder_;
  Decoder<float>& decoder_;
  Elbo<float> elbo_;
  nn::ParamList<float> params_;
  nn::Adam<float> adam_;
  double w_state_ = 1.0, w_reward_ = 1.0;
  std::vector<int> slots_;
  Eigen::MatrixXf contexts_, mask_, targets_, eps_;
  std::vector<int> labels_;
};

}  // namespace cemrl
