#include "cemrl_ros/bag_transition.h"

#include <ros/serialization.h>

#include "cemrl_ros/transition_wire_check.h"

namespace cemrl_ros {

BagDecode decodeBagTransition(const rosbag::MessageInstance& m, std::vector<uint8_t>& scratch,
                              Transition& out, std::string& reason) {
  if (!m.isType<Transition>()) {
    reason = m.getDataType() + " (md5 " + m.getMD5Sum() + "), not cemrl_ros/Transition";
    return BagDecode::WrongType;
  }
  const uint32_t size = m.size();
  if (size > kMaxBagTransitionBytes) {
    reason = "record of " + std::to_string(size) + " bytes, more than any Transition (" +
             std::to_string(kMaxBagTransitionBytes) + ")";
    return BagDecode::Corrupt;
  }
  scratch.resize(size);
  try {
    ros::serialization::OStream bytes(scratch.data(), size);
    m.write(bytes);
  } catch (const ros::serialization::StreamOverrunException&) {
    reason = std::string("record longer than its declared ") + std::to_string(size) + " bytes";
    return BagDecode::Corrupt;
  }
  if (!transitionWireFits(scratch.data(), scratch.size(), reason)) return BagDecode::Corrupt;
  try {
    ros::serialization::IStream in(scratch.data(), size);
    ros::serialization::deserialize(in, out);
  } catch (const ros::serialization::StreamOverrunException& e) {
    // transitionWireFits covers every field; this would be a gap in it.
    reason = std::string("decoder: ") + e.what();
    return BagDecode::Corrupt;
  }
  return BagDecode::Ok;
}

}  // namespace cemrl_ros
