#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <rosbag/message_instance.h>

#include "cemrl_ros/Transition.h"

namespace cemrl_ros {

enum class BagDecode { Ok, WrongType, Corrupt };

// Larger bag records on a transition topic are refused unread: a Transition of any of
// our robots is a few kB, and a corrupt record length must not size a buffer.
constexpr uint32_t kMaxBagTransitionBytes = 16u << 20;

// Decodes one bag message as a cemrl_ros/Transition, as MessageInstance::instantiate
// does, but checks the serialised bytes first (transitionWireFits), so that a corrupt
// array length is refused instead of sizing an allocation. `scratch` holds the bytes
// (reused across calls). WrongType: the message is of another type (`reason` says
// which); Corrupt: the bytes are not a whole Transition (`reason` says where); `out` is
// then unspecified.
BagDecode decodeBagTransition(const rosbag::MessageInstance& m, std::vector<uint8_t>& scratch,
                              Transition& out, std::string& reason);

}  // namespace cemrl_ros
