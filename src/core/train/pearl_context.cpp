#include "cemrl/train/pearl_context.h"

#include <stdexcept>
#include <string>

namespace cemrl {

void PearlContext::index(const ReplayBuffer& buffer,
                         const std::unordered_map<uint64_t, int>& episode_task) {
  // std::map keeps episodes in id order: the same buffer gives the same index, and so
  // the same draws for the same seed.
  // Collection writes episodes contiguously: look the task up once per run of slots
  // (this runs before every pearl collection episode, on up to 1e6 slots).
  std::map<int, std::map<uint64_t, std::vector<int>>> grouped;
  std::vector<int>* run = nullptr;
  uint64_t run_episode = 0;
  bool run_known = false;
  for (int i = 0; i < buffer.size(); ++i) {
    const int s = buffer.slot(i);
    const uint64_t episode = buffer.episode(s);
    if (i == 0 || episode != run_episode) {
      run_episode = episode;
      const auto it = episode_task.find(episode);
      run_known = it != episode_task.end();
      run = run_known ? &grouped[it->second][episode] : nullptr;
    }
    if (run_known) run->push_back(s);
  }
  tasks_.clear();
  episode_task_.clear();
  eligible_.clear();
  for (auto& [task, episodes] : grouped) {
    TaskSlots& t = tasks_[task];
    for (auto& [episode, slots] : episodes) {
      const int begin = static_cast<int>(t.slots.size());
      t.slots.insert(t.slots.end(), slots.begin(), slots.end());
      t.ranges[episode] = {begin, static_cast<int>(t.slots.size())};
      episode_task_[episode] = task;
    }
    if (episodes.size() > 1) eligible_.insert(eligible_.end(), t.slots.begin(), t.slots.end());
  }
}

const PearlContext::TaskSlots* PearlContext::find(int task) const {
  const auto it = tasks_.find(task);
  return it == tasks_.end() ? nullptr : &it->second;
}

int PearlContext::taskOf(uint64_t episode) const {
  const auto it = episode_task_.find(episode);
  return it == episode_task_.end() ? -1 : it->second;
}

int PearlContext::available(int task, uint64_t exclude_episode) const {
  const TaskSlots* t = find(task);
  if (!t) return 0;
  int n = static_cast<int>(t->slots.size());
  const auto r = t->ranges.find(exclude_episode);
  if (r != t->ranges.end()) n -= r->second.second - r->second.first;
  return n;
}

void PearlContext::drawInto(const ReplayBuffer& buffer, int task, uint64_t exclude_episode, int T,
                            std::mt19937_64& rng, Eigen::MatrixXf& features, Eigen::MatrixXf& mask,
                            Eigen::Index b) const {
  if (features.rows() != buffer.featureDim() || features.cols() < (b + 1) * T || mask.rows() != T ||
      mask.cols() <= b) {
    throw std::invalid_argument("PearlContext::drawInto: matrices do not fit T " +
                                std::to_string(T) + " and block " + std::to_string(b));
  }
  const int n = available(task, exclude_episode);
  if (n == 0) {
    features.middleCols(b * T, T).setZero();
    mask.col(b).setZero();
    return;
  }
  const TaskSlots& t = *find(task);
  int skip_begin = 0, skip_len = 0;
  const auto r = t.ranges.find(exclude_episode);
  if (r != t.ranges.end()) {
    skip_begin = r->second.first;
    skip_len = r->second.second - r->second.first;
  }
  // Uniform over the task's slots with the excluded episode's range cut out.
  std::uniform_int_distribution<int> pick(0, n - 1);
  draw_.resize(T);
  for (int k = 0; k < T; ++k) {
    int u = pick(rng);
    if (u >= skip_begin) u += skip_len;
    draw_[k] = t.slots[u];
  }
  buffer.gatherFeatures(draw_, one_);
  features.middleCols(b * T, T) = one_;
  mask.col(b).setOnes();
}

void PearlContext::gather(const ReplayBuffer& buffer, const std::vector<int>& targets, int T,
                          std::mt19937_64& rng, Eigen::MatrixXf& features,
                          Eigen::MatrixXf& mask) const {
  const Eigen::Index B = static_cast<Eigen::Index>(targets.size());
  features.resize(buffer.featureDim(), B * T);
  mask.resize(T, B);
  for (Eigen::Index b = 0; b < B; ++b) {
    const uint64_t episode = buffer.episode(targets[b]);
    drawInto(buffer, taskOf(episode), episode, T, rng, features, mask, b);
  }
}

}  // namespace cemrl
