#include "cemrl_ros/robot_description_check.h"

#include <stdexcept>

#include <urdf/model.h>

namespace cemrl_ros {

void checkRobotDescription(const std::string& urdf_xml, const std::string& env_robot) {
  urdf::Model model;
  if (urdf_xml.empty() || !model.initString(urdf_xml)) {
    throw std::invalid_argument("robot_description is not a URDF that parses (see the urdfdom "
                                "error above); the sim needs the URDF of its robot '" +
                                env_robot + "', models/" + env_robot + ".urdf");
  }
  if (model.getName() != env_robot) {
    throw std::invalid_argument(
        "robot_description is the URDF of '" + model.getName() + "' but the config's env.robot is '" +
        env_robot + "': launch with robot:=" + env_robot + " (sim.launch loads models/ROBOT.urdf; "
        "without the arg it names the robot from the config file's name)");
  }
}

}  // namespace cemrl_ros
