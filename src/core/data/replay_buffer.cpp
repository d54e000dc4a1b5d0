#include "cemrl/data/replay_buffer.h"

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

namespace cemrl {

ReplayBuffer::ReplayBuffer(int capacity, int obs_dim, int action_dim, int latent_dim)
    : capacity_(capacity),
      obs_dim_(obs_dim),
      action_dim_(action_dim),
      latent_dim_(latent_dim),
      layout_{obs_dim, action_dim} {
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
  base_task_.assign(capacity, -1);
  prev_.assign(capacity, -1);
  next_.assign(capacity, -1);
}

void ReplayBuffer::add(uint64_t episode, int step, const Eigen::Ref<const Eigen::VectorXf>& state,
                       const Eigen::Ref<const Eigen::VectorXf>& action, float reward,
                       const Eigen::Ref<const Eigen::VectorXf>& next_state, bool done,
                       float task_param, int base_task) {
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
  if (base_task < -1 || base_task > 127) {
    throw std::invalid_argument("ReplayBuffer::add: base task " + std::to_string(base_task) +
                                " is not in [-1, 127]");
  }
  const int s = head_;
  if (size_ == capacity_) {
    // Overwriting the oldest transition: unlink it from its episode.
    if (next_[s] >= 0 && prev_[next_[s]] == s) prev_[next_[s]] = -1;
    auto it = last_slot_.find(episode_[s]);
    if (it != last_slot_.end() && it->second == s) last_slot_.erase(it);
  }
  prev_[s] = -1;
  next_[s] = -1;
  auto last = last_slot_.find(episode);
  if (last != last_slot_.end() && step_[last->second] == step - 1 &&
      episode_[last->second] == episode) {
    prev_[s] = last->second;
    next_[last->second] = s;
  }
  last_slot_[episode] = s;
  states_.col(s) = state;
  actions_.col(s) = action;
  rewards_[s] = reward;
  next_states_.col(s) = next_state;
  latents_.col(s).setZero();
  done_[s] = done;
  episode_[s] = episode;
  step_[s] = step;
  task_param_[s] = task_param;
  base_task_[s] = static_cast<int8_t>(base_task);
  head_ = (head_ + 1) % capacity_;
  if (size_ < capacity_) ++size_;
  ++total_added_;
}

int ReplayBuffer::slot(int i) const {
  const int oldest = size_ < capacity_ ? 0 : head_;
  return (oldest + i) % capacity_;
}

int ReplayBuffer::previousLink(int slot) const {
  const int j = prev_[slot];
  // Links are made only between consecutive steps of one episode (a dropped message
  // leaves a gap: the window stops there); the check catches an overwritten slot.
  if (j < 0 || episode_[j] != episode_[slot] || step_[j] != step_[slot] - 1) return -1;
  return j;
}

int ReplayBuffer::previousInEpisode(int slot, int back) const {
  int j = slot;
  for (int k = 0; k < back && j >= 0; ++k) j = previousLink(j);
  return j;
}

int ReplayBuffer::contextLength(int slot, int T) const {
  int n = 0;
  for (int j = previousLink(slot); n < T && j >= 0; j = previousLink(j)) ++n;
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

template <typename Col>
void ReplayBuffer::writeFeature(int s, Col&& out) const {
  layout_.write(out, states_.col(s), actions_.col(s), rewards_[s], next_states_.col(s));
}

void ReplayBuffer::gatherContexts(const std::vector<int>& slots, int T, Eigen::MatrixXf& features,
                                  Eigen::MatrixXf& mask) const {
  const int B = static_cast<int>(slots.size());
  features.resize(featureDim(), static_cast<Eigen::Index>(T) * B);
  mask.resize(T, B);
  for (int b = 0; b < B; ++b) {
    // Walk back from the target, filling from the newest entry (k = T - 1) down.
    int j = previousLink(slots[b]);
    for (int k = T - 1; k >= 0; --k) {
      auto col = features.col(static_cast<Eigen::Index>(b) * T + k);
      if (j < 0) {
        col.setZero();
        mask(k, b) = 0.0f;
      } else {
        writeFeature(j, col);
        mask(k, b) = 1.0f;
        j = previousLink(j);
      }
    }
  }
}

void ReplayBuffer::gatherFeatures(const std::vector<int>& slots, Eigen::MatrixXf& features) const {
  features.resize(featureDim(), static_cast<Eigen::Index>(slots.size()));
  for (size_t b = 0; b < slots.size(); ++b) writeFeature(slots[b], features.col(b));
}

int ReplayBuffer::nextSlot(int slot) const {
  const int j = next_[slot];
  if (j < 0 || prev_[j] != slot || episode_[j] != episode_[slot]) return slot;
  return j;
}

void ReplayBuffer::rebuildEpisodeIndex() {
  last_slot_.clear();
  for (int i = 0; i < size_; ++i) {
    const int s = slot(i);
    auto it = last_slot_.find(episode_[s]);
    if (it == last_slot_.end() || step_[s] > step_[it->second]) last_slot_[episode_[s]] = s;
  }
}

// ---------------------------------------------------------------- snapshot
namespace {
constexpr uint32_t kSnapshotMagicV1 = 0x43524250;  // "PBRC": without base tasks
constexpr uint32_t kSnapshotMagic = 0x32524250;    // "PBR2": base task column added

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
  // The ring fills slots 0, 1, ... so slots [0, size) are exactly the used ones: a
  // snapshot grows with the data, not with the capacity.
  const size_t n = static_cast<size_t>(size_);
  auto floats = [&](const Eigen::MatrixXf& m) { w.raw(m.data(), sizeof(float) * m.rows() * n); };
  floats(states_);
  floats(actions_);
  floats(next_states_);
  floats(latents_);
  w.raw(rewards_.data(), sizeof(float) * n);
  w.raw(done_.data(), n);
  w.raw(episode_.data(), sizeof(uint64_t) * n);
  w.raw(step_.data(), sizeof(int) * n);
  w.raw(task_param_.data(), sizeof(float) * n);
  w.raw(base_task_.data(), n);
  w.raw(prev_.data(), sizeof(int) * n);
  w.raw(next_.data(), sizeof(int) * n);
  return out;
}

void ReplayBuffer::deserialize(const std::vector<uint8_t>& bytes) {
  Reader r{bytes};
  const auto magic = r.value<uint32_t>();
  if (magic != kSnapshotMagic && magic != kSnapshotMagicV1) {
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
  if (size < capacity_ && head != size) {
    throw std::runtime_error("replay buffer snapshot is corrupted (size/head)");
  }
  const size_t n = static_cast<size_t>(size);
  auto floats = [&](Eigen::MatrixXf& m) { r.raw(m.data(), sizeof(float) * m.rows() * n); };
  floats(tmp.states_);
  floats(tmp.actions_);
  floats(tmp.next_states_);
  floats(tmp.latents_);
  r.raw(tmp.rewards_.data(), sizeof(float) * n);
  r.raw(tmp.done_.data(), n);
  r.raw(tmp.episode_.data(), sizeof(uint64_t) * n);
  r.raw(tmp.step_.data(), sizeof(int) * n);
  r.raw(tmp.task_param_.data(), sizeof(float) * n);
  if (magic == kSnapshotMagic) r.raw(tmp.base_task_.data(), n);
  r.raw(tmp.prev_.data(), sizeof(int) * n);
  r.raw(tmp.next_.data(), sizeof(int) * n);
  for (int i = 0; i < size; ++i) {
    if (tmp.prev_[i] < -1 || tmp.prev_[i] >= capacity_ || tmp.next_[i] < -1 ||
        tmp.next_[i] >= capacity_) {
      throw std::runtime_error("replay buffer snapshot is corrupted (links)");
    }
    // add() stores steps >= 1 only; contexts compute step - 1.
    if (tmp.step_[i] < 1) throw std::runtime_error("replay buffer snapshot is corrupted (steps)");
    if (tmp.base_task_[i] < -1) {
      throw std::runtime_error("replay buffer snapshot is corrupted (base tasks)");
    }
  }
  if (r.pos != bytes.size()) throw std::runtime_error("replay buffer snapshot has trailing bytes");
  tmp.size_ = size;
  tmp.head_ = head;
  tmp.total_added_ = total;
  tmp.rebuildEpisodeIndex();
  *this = std::move(tmp);
}

}  // namespace cemrl
