// The sim refuses to run next to the URDF of another robot (sim.launch with a walker2d
// config and robot:=half_cheetah), instead of publishing joint states that
// robot_state_publisher cannot place.
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "cemrl_ros/robot_description_check.h"

namespace {

std::string shippedUrdf(const std::string& robot) {
  std::ifstream in(std::string(CEMRL_PACKAGE_DIR) + "/models/" + robot + ".urdf");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string errorOf(const std::string& urdf, const std::string& robot) {
  try {
    cemrl_ros::checkRobotDescription(urdf, robot);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(RobotDescriptionCheck, EveryShippedUrdfMatchesItsRobot) {
  for (const std::string robot : {"half_cheetah", "ant", "walker2d", "hopper"}) {
    ASSERT_FALSE(shippedUrdf(robot).empty()) << robot;
    EXPECT_NO_THROW(cemrl_ros::checkRobotDescription(shippedUrdf(robot), robot)) << robot;
  }
}

TEST(RobotDescriptionCheck, AnotherRobotsUrdfFailsNamingBothAndTheFix) {
  const std::string message = errorOf(shippedUrdf("half_cheetah"), "walker2d");
  EXPECT_NE(message.find("'half_cheetah'"), std::string::npos) << message;
  EXPECT_NE(message.find("'walker2d'"), std::string::npos) << message;
  EXPECT_NE(message.find("robot:=walker2d"), std::string::npos) << message;
  // The hopper's joints are a subset of the walker's: the name tells them apart.
  EXPECT_NE(errorOf(shippedUrdf("walker2d"), "hopper"), "");
}

TEST(RobotDescriptionCheck, EmptyOrBrokenUrdfFails) {
  EXPECT_NE(errorOf("", "half_cheetah").find("models/half_cheetah.urdf"), std::string::npos);
  const std::string hopper = shippedUrdf("hopper");
  const std::string truncated = hopper.substr(0, hopper.size() / 2);
  EXPECT_NE(errorOf(truncated, "hopper").find("not a URDF that parses"), std::string::npos);
}
