# rosdep source for cemrl_ros on Debian 12 (bookworm) with Debian's own ROS 1 packages.
#
# Every key that package.xml uses, mapped to the Debian 12 packages that provide it, so
# that `rosdep install --from-paths . --ignore-src -y` works with this file as the only
# source (no network). docs/packaging.md says how to add it; scripts/check_rosdep.py
# checks it against package.xml, Debian's own database and the installed packages.
#
# rosdep uses the first source (in sources.list.d file-name order) that defines a key.
# Debian's own database (/usr/share/python3-rosdep2/debian.yaml, 10-debian.list) defines
# the ROS keys but misses what this package needs: its nodelet key lacks
# libnodeletlib-tools (the /usr/lib/nodelet/nodelet executable that the launch files run
# with pkg="nodelet"), and a key such as mujoco from another source could lack the Qhull
# and OpenGL files MuJoCo's CMake config needs. So this file is listed first
# (05-cemrl_ros.list), and, because it then also decides those keys for every other
# package on the machine, each key that Debian's database defines is mapped to Debian's
# list plus additions, never less (check_rosdep.py fails otherwise).
#
# Keys that Debian's database lacks use the names of the public rosdistro database where
# it has one (eigen, yaml-cpp, gtest, python3-numpy, python3-matplotlib).

# ---- build tool and message generation
catkin:
  debian:
    bookworm: [catkin, libgtest-dev, libgmock-dev]
message_generation:
  debian:
    bookworm: [ros-message-generation]
message_runtime:
  debian:
    bookworm: [ros-message-runtime]

# ---- ROS client library and messages
roscpp:
  debian:
    bookworm: [libroscpp-dev, libroscpp-core-dev]
xmlrpcpp:
  debian:
    bookworm: [libxmlrpcpp-dev]
std_msgs:
  debian:
    bookworm: [libstd-msgs-dev, python3-std-msgs, ros-std-msgs]
sensor_msgs:
  debian:
    bookworm: [libsensor-msgs-dev, python3-sensor-msgs, ros-sensor-msgs]
geometry_msgs:
  debian:
    bookworm: [libgeometry-msgs-dev, python3-geometry-msgs, ros-geometry-msgs]
std_srvs:
  debian:
    bookworm: [libstd-srvs-dev, python3-std-srvs, ros-std-srvs]
rosgraph_msgs:
  debian:
    bookworm: [libros-rosgraph-msgs-dev, python3-rosgraph-msgs, ros-rosgraph-msgs]
diagnostic_msgs:
  debian:
    bookworm: [libdiagnostic-msgs-dev, python3-diagnostic-msgs, ros-diagnostic-msgs]
diagnostic_updater:
  debian:
    bookworm: [libdiagnostic-updater-dev, python3-diagnostic-updater]
dynamic_reconfigure:
  debian:
    bookworm: [libdynamic-reconfigure-config-init-mutex-dev, python3-dynamic-reconfigure]
nav_msgs:
  debian:
    bookworm: [libnav-msgs-dev, python3-nav-msgs, ros-nav-msgs]

# ---- frames, robot model, bags, nodelets
tf2:
  debian:
    bookworm: [libtf2-dev, python3-tf2]
tf2_ros:
  debian:
    bookworm: [libtf2-ros-dev, python3-tf2-ros]
urdf:
  debian:
    bookworm: [liburdf-dev]
urdfdom:
  debian:
    bookworm: [liburdfdom-dev]
robot_state_publisher:
  debian:
    bookworm: [librobot-state-publisher-dev, ros-robot-state-publisher]
rosbag:
  debian:
    bookworm: [librosbag-dev, python3-rosbag]
nodelet:
  debian:
    bookworm: [libnodelet-dev, libnodeletlib-dev, python3-nodelet, libnodeletlib-tools]
pluginlib:
  debian:
    bookworm: [pluginlib-dev]

# ---- launch and test tools
roslaunch:
  debian:
    bookworm: [python3-roslaunch]
rostest:
  debian:
    bookworm: [librostest-dev, python3-rostest]
rosnode:
  debian:
    bookworm: [python3-rosnode]
gtest:
  debian:
    # catkin_add_gtest builds gtest from the sources in /usr/src/googletest.
    bookworm: [googletest, libgtest-dev]

# ---- system libraries (not in Debian's ROS database)
eigen:
  debian:
    bookworm: [libeigen3-dev]
yaml-cpp:
  debian:
    bookworm: [libyaml-cpp-dev]
cli11:
  debian:
    bookworm: [libcli11-dev]
mujoco:
  debian:
    # MuJoCo's CMake config (find_package(mujoco)) fails without Qhull and the OpenGL
    # development files, which libmujoco-dev does not depend on.
    bookworm: [libmujoco-dev, libqhull-dev, libgl-dev]

# ---- Python modules the scripts import (scripts/plot_*.py, diagnose_holds.py, ...)
python3-numpy:
  debian:
    bookworm: [python3-numpy]
python3-matplotlib:
  debian:
    bookworm: [python3-matplotlib]
