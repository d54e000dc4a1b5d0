#include "cemrl_ros/transition_source.h"

#include <cmath>

namespace cemrl_ros {

uint64_t episodeKey(uint32_t session, uint32_t source, uint32_t episode) {
  return (static_cast<uint64_t>(session & 0xffffu) << 48) |
         (static_cast<uint64_t>(source & 0xffffu) << 32) | episode;
}

namespace {
bool finite(const std::vector<double>& v) {
  for (double x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}
}  // namespace

EntryStatus toBufferEntry(const Transition& msg, int obs_dim, int action_dim, uint64_t episode_key,
                          BufferEntry& out, std::string& reason) {
  if (msg.reset || msg.diverged) return EntryStatus::Skipped;
  if (static_cast<int>(msg.state.size()) != obs_dim ||
      static_cast<int>(msg.next_state.size()) != obs_dim ||
      static_cast<int>(msg.action.size()) != action_dim) {
    reason = "transition has state/next_state/action sizes " + std::to_string(msg.state.size()) +
             "/" + std::to_string(msg.next_state.size()) + "/" + std::to_string(msg.action.size()) +
             ", expected " + std::to_string(obs_dim) + "/" + std::to_string(obs_dim) + "/" +
             std::to_string(action_dim);
    return EntryStatus::Rejected;
  }
  if (!finite(msg.state) || !finite(msg.next_state) || !finite(msg.action) ||
      !std::isfinite(msg.reward) || msg.step < 1) {
    reason = "transition has non-finite values or step 0 without a reset marker";
    return EntryStatus::Rejected;
  }
  out.episode = episode_key;
  out.step = static_cast<int>(msg.step);
  out.state = Eigen::Map<const Eigen::VectorXd>(msg.state.data(), obs_dim).cast<float>();
  out.action = Eigen::Map<const Eigen::VectorXd>(msg.action.data(), action_dim).cast<float>();
  out.next_state = Eigen::Map<const Eigen::VectorXd>(msg.next_state.data(), obs_dim).cast<float>();
  out.reward = static_cast<float>(msg.reward);
  out.done = msg.done;
  out.task_param = msg.task.params.empty() ? 0.0f : static_cast<float>(msg.task.params[0]);
  return EntryStatus::Ok;
}

}  // namespace cemrl_ros
