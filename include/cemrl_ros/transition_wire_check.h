#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace cemrl_ros {

// Checks the ROS wire image of a cemrl_ros/Transition (a bag record's payload) before it
// is decoded. ROS's own decoder resizes every array to the length prefix in the bytes
// before it checks that those bytes exist (ros/serialization.h, VectorSerializer::read),
// so four corrupted bytes make it allocate and zero up to 32 GiB. This walks the fields
// in wire order and checks that every fixed field and every string or array length
// prefix fits in the bytes left, without allocating. An image that passes decodes
// without a StreamOverrunException; trailing bytes are allowed, as ROS allows them.
// On failure `reason` names the field and the sizes.
bool transitionWireFits(const uint8_t* data, std::size_t size, std::string& reason);

// The Transition definition (MD5 of msg/Transition.msg with its nested types) that
// transitionWireFits follows field by field; a unit test compares it with the generated
// message, so that a change of the message cannot leave the check behind.
constexpr const char* kTransitionWireMd5 = "fd9f501a45d15423189ae90feb993a43";

}  // namespace cemrl_ros
