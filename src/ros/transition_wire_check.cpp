#include "cemrl_ros/transition_wire_check.h"

namespace cemrl_ros {

namespace {

// A cursor over the bytes left; every step says whether its field fits.
class WireCursor {
 public:
  WireCursor(const uint8_t* data, std::size_t size, std::string& reason)
      : data_(data), left_(size), reason_(reason) {}

  // A fixed-size field of `bytes` bytes.
  bool fixed(const char* field, std::size_t bytes) {
    if (bytes > left_) {
      reason_ = std::string("truncated at ") + field + ": it needs " + std::to_string(bytes) +
                " bytes, " + std::to_string(left_) + " left";
      return false;
    }
    data_ += bytes;
    left_ -= bytes;
    return true;
  }

  // A string (element_bytes 1) or an array: u32 little-endian length, then the elements.
  bool array(const char* field, std::size_t element_bytes) {
    const uint8_t* prefix = data_;
    if (!fixed(field, 4)) return false;
    const uint64_t count = uint64_t{prefix[0]} | uint64_t{prefix[1]} << 8 |
                           uint64_t{prefix[2]} << 16 | uint64_t{prefix[3]} << 24;
    // At most 2^32 * 8 bytes: no overflow in 64 bits.
    const uint64_t bytes = count * element_bytes;
    if (bytes > left_) {
      reason_ = std::string(field) + " declares " + std::to_string(count) + " elements (" +
                std::to_string(bytes) + " bytes), only " + std::to_string(left_) +
                " bytes left in the message";
      return false;
    }
    data_ += bytes;
    left_ -= static_cast<std::size_t>(bytes);
    return true;
  }

 private:
  const uint8_t* data_;
  std::size_t left_;
  std::string& reason_;
};

}  // namespace

bool transitionWireFits(const uint8_t* data, std::size_t size, std::string& reason) {
  // Field order and sizes of msg/Transition.msg (kTransitionWireMd5): bool is one byte,
  // time is two u32, float64[] an u32 count of 8-byte values.
  WireCursor w(data, size, reason);
  return w.fixed("header.seq", 4) && w.fixed("header.stamp", 8) &&
         w.array("header.frame_id", 1) && w.fixed("episode", 4) && w.fixed("step", 4) &&
         w.fixed("reset", 1) && w.array("state", 8) && w.array("action", 8) &&
         w.fixed("reward", 8) && w.array("next_state", 8) && w.fixed("done", 1) &&
         w.fixed("truncated", 1) && w.fixed("diverged", 1) && w.array("task.name", 1) &&
         w.fixed("task.index", 4) && w.array("task.params", 8) &&
         w.fixed("forward_velocity", 8);
}

}  // namespace cemrl_ros
