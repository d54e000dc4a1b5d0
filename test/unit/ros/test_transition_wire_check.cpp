// transitionWireFits against ROS's own decoder: on every truncation and every length
// prefix inflated by one element both must refuse; on the whole image (trailing bytes
// too) both accept; an inflated prefix far beyond the bytes (which ROS would allocate)
// is refused without allocating, naming the field.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include <ros/serialization.h>

#include "cemrl_ros/Transition.h"
#include "cemrl_ros/transition_wire_check.h"

namespace {

using cemrl_ros::Transition;
using cemrl_ros::transitionWireFits;
namespace ser = ros::serialization;

Transition sample() {
  Transition t;
  t.header.seq = 7;
  t.header.stamp = ros::Time(12, 34);
  t.header.frame_id = "world";
  t.episode = 3;
  t.step = 11;
  t.state.assign(20, 0.25);
  t.action.assign(6, -0.5);
  t.reward = -1.5;
  t.next_state.assign(20, 0.75);
  t.done = true;
  t.task.name = "goal_velocity";
  t.task.index = -1;
  t.task.params = {2.5};
  t.forward_velocity = 1.25;
  return t;
}

std::vector<uint8_t> serialise(const Transition& t) {
  std::vector<uint8_t> bytes(ser::serializationLength(t));
  ser::OStream out(bytes.data(), static_cast<uint32_t>(bytes.size()));
  ser::serialize(out, t);
  return bytes;
}

// ROS's verdict on the bytes (only for images whose lengths are small).
bool rosDecodes(std::vector<uint8_t> bytes) {
  Transition t;
  try {
    ser::IStream in(bytes.data(), static_cast<uint32_t>(bytes.size()));
    ser::deserialize(in, t);
  } catch (const ser::StreamOverrunException&) {
    return false;
  }
  return true;
}

// Offset of each string/array length prefix in serialise(t), from ROS's own lengths of
// the fields before it, and its element size.
struct Prefix {
  std::string field;
  std::size_t offset, element;
};
std::vector<Prefix> prefixes(const Transition& t) {
  const std::size_t header = ser::serializationLength(t.header);
  const std::size_t state = header + 4 + 4 + 1;
  const std::size_t action = state + ser::serializationLength(t.state);
  const std::size_t next_state = action + ser::serializationLength(t.action) + 8;
  const std::size_t task = next_state + ser::serializationLength(t.next_state) + 3;
  const std::size_t params = task + ser::serializationLength(t.task.name) + 4;
  return {{"header.frame_id", 12, 1}, {"state", state, 8},      {"action", action, 8},
          {"next_state", next_state, 8}, {"task.name", task, 1}, {"task.params", params, 8}};
}

uint32_t readU32(const std::vector<uint8_t>& b, std::size_t at) {
  return uint32_t{b[at]} | uint32_t{b[at + 1]} << 8 | uint32_t{b[at + 2]} << 16 |
         uint32_t{b[at + 3]} << 24;
}
void writeU32(std::vector<uint8_t>& b, std::size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + i] = static_cast<uint8_t>(v >> (8 * i));
}

TEST(TransitionWireCheck, FollowsTheGeneratedMessage) {
  EXPECT_STREQ(ros::message_traits::MD5Sum<Transition>::value(), cemrl_ros::kTransitionWireMd5)
      << "msg/Transition.msg changed: update transitionWireFits and kTransitionWireMd5";
}

TEST(TransitionWireCheck, AcceptsWholeImagesOfAnyShape) {
  for (std::size_t n : {0, 1, 6, 20, 300}) {
    Transition t = sample();
    t.state.assign(n, 1.0);
    t.next_state.assign(n / 2, 2.0);
    t.action.assign(n % 7, 3.0);
    t.task.params.assign(n % 3, 4.0);
    t.header.frame_id = std::string(n % 5, 'f');
    t.task.name = std::string(n % 11, 'n');
    std::vector<uint8_t> bytes = serialise(t);
    std::string reason;
    EXPECT_TRUE(transitionWireFits(bytes.data(), bytes.size(), reason)) << n << ": " << reason;
    bytes.push_back(0xab);  // trailing bytes: ROS ignores them too
    EXPECT_TRUE(transitionWireFits(bytes.data(), bytes.size(), reason)) << n << ": " << reason;
    EXPECT_TRUE(rosDecodes(bytes));
  }
}

TEST(TransitionWireCheck, RefusesEveryTruncationAsRosDoes) {
  const std::vector<uint8_t> bytes = serialise(sample());
  for (std::size_t cut = 0; cut < bytes.size(); ++cut) {
    const std::vector<uint8_t> part(bytes.begin(), bytes.begin() + cut);
    std::string reason;
    EXPECT_FALSE(transitionWireFits(part.data(), part.size(), reason)) << "cut at " << cut;
    EXPECT_FALSE(reason.empty());
    EXPECT_FALSE(rosDecodes(part)) << "cut at " << cut;
  }
}

TEST(TransitionWireCheck, RefusesInflatedLengthsNamingTheField) {
  const Transition t = sample();
  const std::vector<uint8_t> good = serialise(t);
  for (const Prefix& p : prefixes(t)) {
    SCOPED_TRACE(p.field);
    const uint32_t declared = readU32(good, p.offset);
    ASSERT_LE(p.offset + 4 + declared * p.element, good.size()) << "offset computed wrong";
    // One element more than there are bytes for (after the last field's bytes, nothing
    // is left): ROS refuses it too.
    std::vector<uint8_t> bytes = good;
    const uint32_t fits = static_cast<uint32_t>((good.size() - p.offset - 4) / p.element);
    writeU32(bytes, p.offset, fits + 1);
    std::string reason;
    EXPECT_FALSE(transitionWireFits(bytes.data(), bytes.size(), reason));
    EXPECT_NE(reason.find(p.field), std::string::npos) << reason;
    EXPECT_FALSE(rosDecodes(bytes));
    // Lengths ROS would allocate gigabytes for: refused from the prefix alone.
    for (uint32_t huge : {0x10000000u, 0x7fffffffu, 0xffffffffu}) {
      writeU32(bytes, p.offset, huge);
      reason.clear();
      EXPECT_FALSE(transitionWireFits(bytes.data(), bytes.size(), reason)) << huge;
      EXPECT_NE(reason.find(std::to_string(huge) + " elements"), std::string::npos) << reason;
    }
  }
  // A shorter declared length shifts the fields after it: still whole images or refused,
  // never an overrun (ROS agrees in each case).
  for (const Prefix& p : prefixes(t)) {
    std::vector<uint8_t> bytes = good;
    const uint32_t declared = readU32(good, p.offset);
    if (declared == 0) continue;
    writeU32(bytes, p.offset, declared - 1);
    std::string reason;
    EXPECT_EQ(transitionWireFits(bytes.data(), bytes.size(), reason), rosDecodes(bytes))
        << p.field << ": " << reason;
  }
}

}  // namespace
