# A rosdistro index for working without network (docs/packaging.md), through
# ROSDISTRO_INDEX_URL=file://<package>/rosdep/offline_index.yaml:
#   - `rosdep update` always reads a rosdistro index (by default on github.com) and,
#     without one, aborts before it writes its cache;
#   - `bloom-generate rosdebian --ros-distro noetic` looks the distribution up in it
#     (KeyError: 'noetic' otherwise) to learn that it is a ROS 1 one.
# Debian's ROS has no distribution of its own; `noetic` is the ROS 1 release it matches
# (ros_comm 1.15). Its distribution file lists no repositories: every key of package.xml
# resolves through cemrl_ros.yaml, none through a ROS release.
%YAML 1.1
---
type: index
version: 4
distributions:
  noetic:
    distribution: [noetic_distribution.yaml]
    distribution_status: active
    distribution_type: ros1
    python_version: 3
