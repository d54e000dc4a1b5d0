#pragma once

#include <string>

namespace cemrl {

// One actuated joint's state as a robot driver reports it (sensor_msgs/JointState's
// fields, without ROS): so that publishers read the simulation through the Environment
// instead of MuJoCo's arrays.
struct JointState {
  std::string name;
  double position = 0.0;  // rad (hinge) or m (slide)
  double velocity = 0.0;  // rad/s or m/s
  double effort = 0.0;    // N m or N: the normalised control times the actuator's gear
};

}  // namespace cemrl
