#pragma once

#include <cstdint>
#include <string>

#include "cemrl/eigen_core.h"

#include "cemrl_ros/Transition.h"

namespace cemrl_ros {

// A Transition message checked and converted for the replay buffer. Reset markers and
// diverged steps carry no (s, a, r, s') to learn from; malformed ones are rejected.
struct BufferEntry {
  uint64_t episode = 0;  // unique across sources: see episodeKey
  int step = 0;
  Eigen::VectorXf state, action, next_state;
  float reward = 0;
  bool done = false;
  float task_param = 0;
  std::string task_name;  // ground truth, for class supervision only
};

enum class EntryStatus { Ok, Skipped, Rejected };

// `source` numbers the topic or bag file; `session` separates runs of the same source
// (a restarted sim counts episodes from 1 again).
uint64_t episodeKey(uint32_t session, uint32_t source, uint32_t episode);

EntryStatus toBufferEntry(const Transition& msg, int obs_dim, int action_dim, uint64_t episode_key,
                          BufferEntry& out, std::string& reason);

}  // namespace cemrl_ros
