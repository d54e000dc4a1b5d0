#pragma once

namespace cemrl {

// How fast a body moves, in its own frame (a geometry_msgs/Twist's fields, without ROS).
struct BodyVelocity {
  double linear[3] = {0.0, 0.0, 0.0};   // m/s of the body's origin, along its x, y, z
  double angular[3] = {0.0, 0.0, 0.0};  // rad/s about its x, y, z
};

}  // namespace cemrl
