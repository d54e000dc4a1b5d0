<?xml version="1.0"?>
<package format="3">
  <name>cemrl_ros</name>
  <version>0.1.0</version>
  <description>
    CEMRL for ROS 1: a Gaussian-mixture task encoder infers, tick by tick, which task a
    robot faces from its last T transitions; a SAC policy acts on (state, task code).
    MuJoCo half-cheetah with non-stationary tasks, a ROS-free core and thin nodes.
  </description>
  <maintainer email="cemrl-ros@example.org">cemrl_ros developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>

  <depend>roscpp</depend>
  <depend>std_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>std_srvs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>urdf</depend>
  <depend>rosbag</depend>
  <depend>nodelet</depend>
  <depend>eigen</depend>
  <depend>yaml-cpp</depend>
  <!-- find_package(urdfdom) in CMakeLists.txt: the unit tests parse the URDF twins. -->
  <build_depend>urdfdom</build_depend>
  <!-- MuJoCo 2.2.2 (Debian libmujoco-dev) and CLI11 have no rosdep keys here;
       scripts/debian_packages.txt installs them. -->
  <exec_depend>robot_state_publisher</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>gtest</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
