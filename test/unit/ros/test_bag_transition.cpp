// decodeBagTransition on a bag written here: good transitions decode as written, a
// record whose state length was inflated in the file is refused as corrupt (naming the
// field) without allocating, a message of another type is reported as such, and the
// messages after a corrupt one still decode.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <std_msgs/String.h>

#include "cemrl_ros/bag_transition.h"

namespace {

using cemrl_ros::BagDecode;
using cemrl_ros::Transition;

// frame_id of the message whose state length this test corrupts in the file.
const char* const kMarker = "corrupt_me_7f3a";

Transition make(uint32_t step, const std::string& frame) {
  Transition t;
  t.header.stamp = ros::Time(100 + step);
  t.header.frame_id = frame;
  t.episode = 1;
  t.step = step;
  t.state.assign(20, 0.5 * step);
  t.action.assign(6, 0.1);
  t.reward = -1.0;
  t.next_state.assign(20, 0.5 * step + 0.5);
  t.task.name = "goal_velocity";
  t.task.params = {1.5};
  return t;
}

// The state length prefix of the marked message, in an uncompressed bag: after the
// frame_id bytes come episode, step and reset (9 bytes).
void inflateMarkedState(const std::string& path, uint32_t count) {
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const std::size_t at = bytes.find(kMarker);
  ASSERT_NE(at, std::string::npos);
  ASSERT_EQ(bytes.find(kMarker, at + 1), std::string::npos);
  const std::size_t prefix = at + std::string(kMarker).size() + 9;
  ASSERT_EQ(static_cast<uint8_t>(bytes[prefix]), 20u) << "not the state length";
  for (int i = 0; i < 4; ++i) bytes[prefix + i] = static_cast<char>(count >> (8 * i));
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

TEST(BagTransition, RefusesCorruptLengthsAndReadsOn) {
  const std::string path =
      testing::TempDir() + "cemrl_bag_transition_" + std::to_string(::getpid()) + ".bag";
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    bag.write("transition", ros::Time(101), make(1, "world"));
    bag.write("transition", ros::Time(102), make(2, kMarker));
    bag.write("transition", ros::Time(103), make(3, "world"));
    std_msgs::String other;
    other.data = "not a transition";
    // Another topic: rosbag keeps one connection (one type) per topic in a bag.
    bag.write("chatter", ros::Time(104), other);
  }
  inflateMarkedState(path, 0x40000000u);  // 8 GiB of doubles, were it believed

  rosbag::Bag bag(path, rosbag::bagmode::Read);
  rosbag::View view(bag);
  std::vector<uint8_t> scratch;
  std::vector<BagDecode> verdicts;
  std::vector<std::string> reasons;
  std::vector<uint32_t> steps;
  for (const rosbag::MessageInstance& m : view) {
    Transition t;
    std::string reason;
    verdicts.push_back(cemrl_ros::decodeBagTransition(m, scratch, t, reason));
    reasons.push_back(reason);
    if (verdicts.back() == BagDecode::Ok) {
      steps.push_back(t.step);
      EXPECT_EQ(t.state, make(t.step, "").state);
      EXPECT_EQ(t.task.params, std::vector<double>{1.5});
    }
  }
  ASSERT_EQ(verdicts.size(), 4u);
  EXPECT_EQ(verdicts[0], BagDecode::Ok);
  EXPECT_EQ(verdicts[1], BagDecode::Corrupt);
  EXPECT_NE(reasons[1].find("state declares 1073741824 elements"), std::string::npos)
      << reasons[1];
  EXPECT_EQ(verdicts[2], BagDecode::Ok) << "the message after a corrupt one";
  EXPECT_EQ(verdicts[3], BagDecode::WrongType);
  EXPECT_NE(reasons[3].find("std_msgs/String"), std::string::npos) << reasons[3];
  EXPECT_EQ(steps, (std::vector<uint32_t>{1, 3}));
  EXPECT_LT(scratch.capacity(), 4096u) << "a corrupt length sized the buffer";
  bag.close();
  std::remove(path.c_str());
}

}  // namespace
