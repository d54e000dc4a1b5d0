// List parameters (bag files, transition topics) in every form a user can write them.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "cemrl_ros/string_list_param.h"

namespace {

using cemrl_ros::stringList;
using Names = std::vector<std::string>;

XmlRpc::XmlRpcValue list(const Names& names) {
  XmlRpc::XmlRpcValue v;
  v.setSize(static_cast<int>(names.size()));
  for (size_t i = 0; i < names.size(); ++i) v[static_cast<int>(i)] = names[i];
  return v;
}

TEST(StringList, YamlListAsItIs) {
  EXPECT_EQ(stringList(list({"a.bag", "/data/b c.bag"}), "bags"), (Names{"a.bag", "/data/b c.bag"}));
  EXPECT_EQ(stringList(list({}), "bags"), Names{});
}

TEST(StringList, OneStringSplitOnCommasAndSpaces) {
  EXPECT_EQ(stringList(XmlRpc::XmlRpcValue("a.bag"), "bags"), Names{"a.bag"});
  EXPECT_EQ(stringList(XmlRpc::XmlRpcValue(" a.bag, b.bag  c.bag,"), "bags"),
            (Names{"a.bag", "b.bag", "c.bag"}));
  EXPECT_EQ(stringList(XmlRpc::XmlRpcValue(""), "bags"), Names{});
}

TEST(StringList, OtherTypesNameTheParameter) {
  for (XmlRpc::XmlRpcValue bad : {XmlRpc::XmlRpcValue(3), XmlRpc::XmlRpcValue(true),
                                  XmlRpc::XmlRpcValue(2.5)}) {
    try {
      stringList(bad, "transition_topics");
      ADD_FAILURE() << "accepted " << bad.toXml();
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("~transition_topics"), std::string::npos) << e.what();
    }
  }
  XmlRpc::XmlRpcValue mixed = list({"a", "b"});
  mixed[1] = 7;
  EXPECT_THROW(stringList(mixed, "bags"), std::invalid_argument);
  EXPECT_THROW(stringList(list({"a", ""}), "bags"), std::invalid_argument);
}

}  // namespace
