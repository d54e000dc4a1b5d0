#include "cemrl/train/reconstruction_trainer.h"

#include <limits>

#include "cemrl/nn/random.h"

namespace cemrl {

namespace {
nn::ParamList<float> jointParams(GmmEncoder<float>& encoder, Decoder<float>& decoder) {
  nn::ParamList<float> list = encoder.params();
  nn::appendParams(list, decoder.params());
  return list;
}

uint64_t mix(uint64_t x) {  // splitmix64 finaliser: a stable hash of the episode id
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}
}  // namespace

ReconstructionTrainer::ReconstructionTrainer(const ReconstructionConfig& config,
                                             GmmEncoder<float>& encoder, Decoder<float>& decoder)
    : config_(config),
      encoder_(encoder),
      decoder_(decoder),
      elbo_(config.alpha_kl, config.beta_kl, config.class_loss_weight),
      params_(jointParams(encoder, decoder)),
      adam_(params_, config.lr) {}

bool ReconstructionTrainer::isValidationEpisode(uint64_t episode, double fraction) {
  return static_cast<double>(mix(episode) >> 11) * 0x1.0p-53 < fraction;
}

bool ReconstructionTrainer::splitAvailable(const ReplayBuffer& buffer, bool validation) const {
  if (pearl_) {
    for (int s : pearl_->eligibleSlots()) {
      if (isValidationEpisode(buffer.episode(s), config_.validation_fraction) == validation) {
        return true;
      }
    }
    return false;
  }
  for (int i = 0; i < buffer.size(); ++i) {
    const int s = buffer.slot(i);
    if (buffer.contextLength(s, 1) >= 1 &&
        isValidationEpisode(buffer.episode(s), config_.validation_fraction) == validation) {
      return true;
    }
  }
  return false;
}

void ReconstructionTrainer::sampleSplit(const ReplayBuffer& buffer, Split split, int count,
                                        std::mt19937_64& rng, std::vector<int>& slots) const {
  slots.clear();
  std::vector<int> draw;
  // Targets need at least one context transition: an empty window is the prior, with
  // nothing to learn from.
  while (static_cast<int>(slots.size()) < count) {
    if (pearl_) {
      // Targets whose task has another episode: a context to learn from.
      const std::vector<int>& eligible = pearl_->eligibleSlots();
      std::uniform_int_distribution<size_t> pick(0, eligible.size() - 1);
      draw.resize(count);
      for (int& s : draw) s = eligible[pick(rng)];
    } else {
      buffer.sample(count, rng, draw, 1);
    }
    for (int s : draw) {
      const bool held_out = isValidationEpisode(buffer.episode(s), config_.validation_fraction);
      const bool wanted = split == Split::All || (split == Split::Validation) == held_out;
      if (wanted && static_cast<int>(slots.size()) < count) slots.push_back(s);
    }
  }
}

ElboTerms ReconstructionTrainer::batchLoss(const ReplayBuffer& buffer, const Normalizer& normalizer,
                                           const std::vector<int>& slots, std::mt19937_64& rng,
                                           bool with_gradients) {
  const int T = encoder_.config().context_length;
  const int KD = encoder_.config().num_classes * encoder_.config().latent_dim;
  if (pearl_) {
    pearl_->gather(buffer, slots, T, rng, contexts_, mask_);
  } else {
    buffer.gatherContexts(slots, T, contexts_, mask_);
  }
  normalizer.applyMasked(contexts_, mask_);
  buffer.gatherFeatures(slots, targets_);
  normalizer.apply(targets_);
  eps_.resize(KD, static_cast<Eigen::Index>(slots.size()));
  nn::fillNormal(eps_, rng);
  if (config_.class_supervision) {
    labels_.resize(slots.size());
    for (size_t b = 0; b < slots.size(); ++b) labels_[b] = buffer.baseTask(slots[b]);
  }
  return elbo_.compute(encoder_, decoder_, contexts_, mask_, targets_, eps_, w_state_, w_reward_,
                       with_gradients, config_.class_supervision ? &labels_ : nullptr);
}

ReconstructionStats ReconstructionTrainer::train(const ReplayBuffer& buffer,
                                                 const Normalizer& normalizer,
                                                 std::mt19937_64& rng) {
  ReconstructionStats stats;
  if (pearl_ && pearl_->eligibleSlots().empty()) return stats;  // no task seen twice yet
  // One fixed validation batch per epoch: comparable losses across checks.
  // With few episodes one side of the split can be empty: then no early stopping, or
  // training on everything.
  std::vector<int> validation;
  const bool has_validation = config_.validation_fraction > 0 && config_.patience > 0 &&
                              splitAvailable(buffer, true) && splitAvailable(buffer, false);
  const Split train_split = has_validation ? Split::Train : Split::All;
  if (has_validation) sampleSplit(buffer, Split::Validation, config_.batch_size, rng, validation);
  std::mt19937_64 val_rng(rng());

  double best = std::numeric_limits<double>::infinity();
  int since_best = 0;
  std::vector<Eigen::MatrixXf> best_params;
  double sum_state = 0, sum_reward = 0, sum_loss = 0, sum_kl_z = 0, sum_kl_y = 0;
  int window = 0;
  for (int step = 1; step <= config_.max_steps; ++step) {
    sampleSplit(buffer, train_split, config_.batch_size, rng, slots_);
    adam_.zeroGrad();
    const ElboTerms terms = batchLoss(buffer, normalizer, slots_, rng, true);
    adam_.step();
    stats.steps = step;
    sum_state += terms.state_loss;
    sum_reward += terms.reward_loss;
    sum_loss += terms.loss;
    sum_kl_z += terms.kl_z;
    sum_kl_y += terms.kl_y;
    ++window;

    if (config_.adaptive_weights && step % config_.reweight_interval == 0 && sum_state > 0 &&
        sum_reward > 0) {
      // Each term gets weight proportional to the inverse of its recent size, the two
      // weights summing to 2: neither the 20-dim state nor the scalar reward dominates.
      const double inv_s = 1.0 / sum_state, inv_r = 1.0 / sum_reward;
      w_state_ = 2.0 * inv_s / (inv_s + inv_r);
      w_reward_ = 2.0 * inv_r / (inv_s + inv_r);
    }
    if (step % config_.eval_interval == 0 || step == config_.max_steps) {
      stats.train_loss = sum_loss / window;
      stats.state_loss = sum_state / window;
      stats.reward_loss = sum_reward / window;
      stats.kl_z = sum_kl_z / window;
      stats.kl_y = sum_kl_y / window;
      sum_state = sum_reward = sum_loss = sum_kl_z = sum_kl_y = 0;
      window = 0;
      if (has_validation) {
        // Unweighted loss, so that re-weighting does not fake an improvement.
        std::mt19937_64 fixed(val_rng);
        const double w_s = w_state_, w_r = w_reward_;
        w_state_ = w_reward_ = 1.0;
        const double loss = batchLoss(buffer, normalizer, validation, fixed, false).loss;
        w_state_ = w_s;
        w_reward_ = w_r;
        if (loss < best) {
          best = loss;
          since_best = 0;
          best_params.resize(params_.size());
          for (size_t i = 0; i < params_.size(); ++i) best_params[i] = params_[i].valueMap();
        } else {
          since_best += config_.eval_interval;
          if (since_best >= config_.patience) {
            stats.stopped_early = true;
            break;
          }
        }
      }
    }
  }
  if (!best_params.empty()) {
    for (size_t i = 0; i < params_.size(); ++i) params_[i].valueMap() = best_params[i];
  }
  stats.validation_loss = best;
  stats.state_weight = w_state_;
  stats.reward_weight = w_reward_;
  return stats;
}

}  // namespace cemrl
