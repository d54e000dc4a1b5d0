#pragma once

namespace cemrl {

// Where a body is in the world frame (a tf transform's fields, without ROS).
struct BodyPose {
  double position[3] = {0.0, 0.0, 0.0};          // x, y, z (m)
  double orientation[4] = {1.0, 0.0, 0.0, 0.0};  // unit quaternion w, x, y, z
};

}  // namespace cemrl
