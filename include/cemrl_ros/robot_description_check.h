#pragma once

#include <string>

namespace cemrl_ros {

// robot_state_publisher draws the robot of the URDF in robot_description, the sim steps
// the robot of its config's env.robot. When they differ (a walker2d config launched next
// to the cheetah's URDF) the joint states name joints the URDF does not have, and tf
// shows a robot that is not the one simulated. The URDF's <robot name> must therefore be
// env.robot (models/ROBOT.urdf are named so).
// Throws std::invalid_argument naming both robots, or saying why the URDF does not parse.
void checkRobotDescription(const std::string& urdf_xml, const std::string& env_robot);

}  // namespace cemrl_ros
