#include "cemrl_ros/transition_source.h"

#include <limits>
#include <string>

#include "cemrl_ros/belief_conversions.h"

namespace cemrl_ros {

uint64_t episodeKey(uint32_t session, uint32_t source, uint32_t episode) {
  return (static_cast<uint64_t>(session & 0xffffu) << 48) |
         (static_cast<uint64_t>(source & 0xffffu) << 32) | episode;
}

EntryStatus toBufferEntry(const Transition& msg, int obs_dim, int action_dim, uint64_t episode_key,
                          BufferEntry& out, std::string& reason) {
  if (msg.reset || msg.diverged) return EntryStatus::Skipped;
  // The same size and finiteness check as the inference and policy nodes apply.
  TransitionInput input;
  if (!transitionFromMsg(msg, obs_dim, action_dim, input, reason)) return EntryStatus::Rejected;
  if (msg.step < 1) {
    reason = "transition with step 0 without a reset marker";
    return EntryStatus::Rejected;
  }
  if (msg.step > static_cast<uint32_t>(std::numeric_limits<int>::max())) {
    reason = "step " + std::to_string(msg.step) + " out of range";
    return EntryStatus::Rejected;
  }
  out.episode = episode_key;
  out.step = static_cast<int>(msg.step);
  out.state = std::move(input.state);
  out.action = std::move(input.action);
  out.next_state = std::move(input.next_state);
  out.reward = input.reward;
  out.done = msg.done;
  out.task_param = msg.task.params.empty() ? 0.0f : static_cast<float>(msg.task.params[0]);
  out.task_name = msg.task.name;
  return EntryStatus::Ok;
}

}  // namespace cemrl_ros
