#include "cemrl/data/replay_buffer.h"

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

namespace cemrl {

ReplayBuffer::ReplayBuffer(int capacity, int obs_dim, int action_dim, int latent_dim)
    : capacity_(capacity), obs_dim_(obs_dim), action_dim_(action_dim), latent_dim_(latent_dim) {
  if (capacity < 1 || obs_dim < 1 || action_dim < 1 || latent_dim < 1) {
    throw std::invalid_argument("ReplayBuffer: capacity and dimensions must be >= 1");
  }
  states_ = Eigen::MatrixXf::Zero(obs_dim, capacity);
  actions_ = Eigen::MatrixXf::Zero(action_dim, capacity);
  next_states_ = Eigen::MatrixXf::Zero(obs_dim, capacity);
  latents_ = Eigen::MatrixXf::Zero(latent_dim, capacity);
  rewards_ = Eigen::RowVectorXf::Zero(capacity);
  done_.assign(capacity, 0);
  episode_.assign(capacity, 0);
  step_.assign(capacity, 0);
  task_param_.assign(capacity, 0.0f);
}

void ReplayBuffer::add(uint64_t episode, int step, const Eigen::Ref<const Eigen::VectorXf>& state,
                       const Eigen::Ref<const Eigen::VectorXf>& action, float reward,
                       const Eigen::Ref<const Eigen::VectorXf>& next_state, bool done,
                       float task_param) {
  if (state.size() != obs_dim_ || next_state.size() != obs_dim_ || action.size() != action_dim_) {
    throw std::invalid_argument("ReplayBuffer::add: expected state/next_state of " +
                                std::to_string(obs_dim_) + " and action of " +
                                std::to_string(action_dim_) + " entries, got " +
                                std::to_string(state.size()) + "/" +
                                std::to_string(next_state.size()) + " and " +
                                std::to_string(action.size()));
  }
  if (!state.allFinite() || !next_state.allFinite() || !action.allFinite() ||
      !std::isfinite(reward)) {
    throw std::invalid_argument("ReplayBuffer::add: non-finite values");
  }
  if (step < 1) throw std::invalid_argument("ReplayBuffer::add: step must be >= 1");
  const int s = head_;
  states_.col(s) = state;
  actions_.col(s) = action;
  rewards_[s] = reward;
  next_states_.col(s) = next_state;
  latents_.col(s).setZero();
  done_[s] = done;
  episode_[s] = episode;
  step_[s] = step;
  task_param_[s] = task_param;
  head_ = (head_ + 1) % capacity_;
  if (size_ < capacity_) ++size_;
  ++total_added_;
}

int ReplayBuffer::slot(int i) const {
  const int oldest = size_ < capacity_ ? 0 : head_;
  return (oldest + i) % capacity_;
}

int ReplayBuffer::previousInEpisode(int slot, int back) const {
  const int oldest = size_ < capacity_ ? 0 : head_;
  const int age_index = (slot - oldest + capacity_) % capacity_;
  if (back > age_index) return -1;  // overwritten or never written
  const int j = (slot - back + capacity_) % capacity_;
  // The step check makes the context exact even where transitions of an episode
  // went missing (a dropped message): the window stops at the gap.
  if (episode_[j] != episode_[slot] || step_[j] != step_[slot] - back) return -1;
  return j;
}

int ReplayBuffer::contextLength(int slot, int T) const {
  int n = 0;
  while (n < T && previousInEpisode(slot, n + 1) >= 0) ++n;
  return n;
}

void ReplayBuffer::sample(int count, std::mt19937_64& rng, std::vector<int>& slots,
                          int min_context) const {
  if (size_ == 0) throw std::logic_error("ReplayBuffer::sample: the buffer is empty");
  slots.resize(count);
  std::uniform_int_distribution<int> pick(0, size_ - 1);
  for (int b = 0; b < count; ++b) {
    int s = slot(pick(rng));
    // Rejection is cheap: only the first transitions of each episode lack a context.
    for (int tries = 0; min_context > 0 && contextLength(s, min_context) < min_context; ++tries) {
      if (tries > 1000) {
        throw std::logic_error("ReplayBuffer::sample: no transition with a context of " +
                               std::to_string(min_context));
      }
      s = slot(pick(rng));
    }
    slots[b] = s;
  }
}

namespace {
template <typename Col>
void writeFeature(const ReplayBuffer& buffer, int s, Col&& out) {
  const int o = buffer.obsDim(), a = buffer.actionDim();
  out.segment(0, o) = buffer.states().col(s);
  out.segment(o, a) = buffer.actions().col(s);
  out[o + a] = buffer.rewards()[s];
  out.segment(o + a + 1, o) = buffer.nextStates().col(s);
}
}  // namespace

void ReplayBuffer::gatherContexts(const std::vector<int>& slots, int T, Eigen::MatrixXf& features,
                                  Eigen::MatrixXf& mask) const {
  const int B = static_cast<int>(slots.size());
  features.resize(featureDim(), static_cast<Eigen::Index>(T) * B);
  mask.resize(T, B);
  for (int b = 0; b < B; ++b) {
    for (int k = 0; k < T; ++k) {
      const int j = previousInEpisode(slots[b], T - k);
      auto col = features.col(static_cast<Eigen::Index>(b) * T + k);
      if (j < 0) {
        col.setZero();
        mask(k, b) = 0.0f;
      } else {
        writeFeature(*this, j, col);
        mask(k, b) = 1.0f;
      }
    }
  }
}

void ReplayBuffer::gatherFeatures(const std::vector<int>& slots, Eigen::MatrixXf& features) const {
  features.resize(featureDim(), static_cast<Eigen::Index>(slots.size()));
  for (size_t b = 0; b < slots.size(); ++b) writeFeature(*this, slots[b], features.col(b));
}

int ReplayBuffer::nextSlot(int slot) const {
  const int j = (slot + 1) % capacity_;
  const int newest = (head_ - 1 + capacity_) % capacity_;
  if (slot == newest || episode_[j] != episode_[slot] || step_[j] != step_[slot] + 1) return slot;
  return j;
}

// ---------------------------------------------------------------- snapshot
namespace {
constexpr uint32_t kSnapshotMagic = 0x43524250;  // "PBRC"

struct Writer {
  std::vector<uint8_t>& out;
  void raw(const void* p, size_t n) {
    const auto* b = static_cast<const uint8_t*>(p);
    out.insert(out.end(), b, b + n);
  }
  template <typename T>
  void value(const T& v) { raw(&v, sizeof(T)); }
};

struct Reader {
  const std::vector<uint8_t>& in;
  size_t pos = 0;
  void raw(void* p, size_t n) {
    if (n > in.size() - pos) throw std::runtime_error("replay buffer snapshot is truncated");
    std::memcpy(p, in.data() + pos, n);
    pos += n;
  }
  template <typename T>
  T value() {
    T v;
    raw(&v, sizeof(T));
    return v;
  }
};
}  // namespace

std::vector<uint8_t> ReplayBuffer::serialize() const {
  std::vector<uint8_t> out;
  Writer w{out};
  w.value(kSnapshotMagic);
  for (int v : {capacity_, obs_dim_, action_dim_, latent_dim_, size_, head_}) w.value(v);
  w.value(total_added_);
  auto floats = [&](const float* p, Eigen::Index n) { w.raw(p, sizeof(float) * n); };
  floats(states_.data(), states_.size());
  floats(actions_.data(), actions_.size());
  floats(next_states_.data(), next_states_.size());
  floats(latents_.data(), latents_.size());
  floats(rewards_.data(), rewards_.size());
  w.raw(done_.data(), done_.size());
  w.raw(episode_.data(), sizeof(uint64_t) * episode_.size());
  w.raw(step_.data(), sizeof(int) * step_.size());
  w.raw(task_param_.data(), sizeof(float) * task_param_.size());
  return out;
}

void ReplayBuffer::deserialize(const std::vector<uint8_t>& bytes) {
  Reader r{bytes};
  if (r.value<uint32_t>() != kSnapshotMagic) {
    throw std::runtime_error("not a replay buffer snapshot");
  }
  const int dims[4] = {r.value<int>(), r.value<int>(), r.value<int>(), r.value<int>()};
  if (dims[0] != capacity_ || dims[1] != obs_dim_ || dims[2] != action_dim_ ||
      dims[3] != latent_dim_) {
    throw std::runtime_error(
        "replay buffer snapshot is for capacity " + std::to_string(dims[0]) + ", obs " +
        std::to_string(dims[1]) + ", action " + std::to_string(dims[2]) + ", latent " +
        std::to_string(dims[3]) + "; this buffer has " + std::to_string(capacity_) + ", " +
        std::to_string(obs_dim_) + ", " + std::to_string(action_dim_) + ", " +
        std::to_string(latent_dim_));
  }
  const int size = r.value<int>(), head = r.value<int>();
  const auto total = r.value<uint64_t>();
  if (size < 0 || size > capacity_ || head < 0 || head >= capacity_) {
    throw std::runtime_error("replay buffer snapshot is corrupted (size/head)");
  }
  // Read into a copy first so that a truncated image leaves this buffer untouched.
  ReplayBuffer tmp(capacity_, obs_dim_, action_dim_, latent_dim_);
  auto floats = [&](float* p, Eigen::Index n) { r.raw(p, sizeof(float) * n); };
  floats(tmp.states_.data(), tmp.states_.size());
  floats(tmp.actions_.data(), tmp.actions_.size());
  floats(tmp.next_states_.data(), tmp.next_states_.size());
  floats(tmp.latents_.data(), tmp.latents_.size());
  floats(tmp.rewards_.data(), tmp.rewards_.size());
  r.raw(tmp.done_.data(), tmp.done_.size());
  r.raw(tmp.episode_.data(), sizeof(uint64_t) * tmp.episode_.size());
  r.raw(tmp.step_.data(), sizeof(int) * tmp.step_.size());
  r.raw(tmp.task_param_.data(), sizeof(float) * tmp.task_param_.size());
  if (r.pos != bytes.size()) throw std::runtime_error("replay buffer snapshot has trailing bytes");
  tmp.size_ = size;
  tmp.head_ = head;
  tmp.total_added_ = total;
  *this = std::move(tmp);
}

}  // namespace cemrl
