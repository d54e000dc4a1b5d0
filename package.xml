<?xml version="1.0"?>
<package format="3">
  <name>cemrl_ros</name>
  <version>0.1.0</version>
  <description>
    CEMRL for ROS 1: a Gaussian-mixture task encoder infers, tick by tick, which task a
    robot faces from its last T transitions; a SAC policy acts on (state, task code).
    MuJoCo half-cheetah with non-stationary tasks, a ROS-free core and thin nodes.
  </description>
  <!-- git log has no public author address; this is the project's shared one. -->
  <maintainer email="cemrl-ros@users.noreply.github.com">cemrl_ros developers</maintainer>
  <license>BSD-3-Clause</license>
  <!-- No url tags: the repository has no public URL yet (no git remote, none in docs). -->

  <!-- Every key resolves through rosdep/cemrl_ros.yaml (Debian 12 package names);
       docs/packaging.md says how to use it, scripts/check_rosdep.py checks it. -->

  <buildtool_depend>catkin</buildtool_depend>

  <!-- msg/ and srv/: generated at build time, the generated headers are installed. -->
  <build_depend>message_generation</build_depend>
  <build_export_depend>message_runtime</build_export_depend>
  <exec_depend>message_runtime</exec_depend>

  <!-- find_package(catkin COMPONENTS ...) in CMakeLists.txt, exported by catkin_package. -->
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
  <!-- cfg/*.cfg: the live settings of policy_node, sim_node and gait_node (the C++
       server, the generator at build time, the Python client for dynparam and the
       dynamic_reconfigure rostest). -->
  <depend>dynamic_reconfigure</depend>
  <!-- sim_node's ground-truth odom (nav_msgs/Odometry). -->
  <depend>nav_msgs</depend>
  <!-- Included directly: xmlrpcpp by the installed headers (include/cemrl_ros/*_param*.h),
       pluginlib by the nodelets' class_list_macros; the nodelet manager loads the
       nodelets through pluginlib at run time. -->
  <depend>xmlrpcpp</depend>
  <depend>pluginlib</depend>

  <!-- System libraries the core links and its installed headers include. -->
  <depend>eigen</depend>
  <depend>yaml-cpp</depend>
  <depend>mujoco</depend>
  <!-- Header-only, used by the command-line tools (src/tools/) only. -->
  <build_depend>cli11</build_depend>

  <!-- Run by the launch files (sim.launch: robot_state_publisher; record.launch: rosbag
       record) and needed to use them at all. -->
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <!-- Imported by the Python scripts (scripts/plot_*.py, diagnose_holds.py, ...;
       plot_bag.py also imports rosbag, declared above). -->
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>

  <!-- urdfdom: only the unit tests parse the URDF twins with it directly (CMakeLists.txt
       finds it inside if(CATKIN_ENABLE_TESTING)). -->
  <test_depend>urdfdom</test_depend>
  <test_depend>gtest</test_depend>
  <!-- test/ros/*.test, hztest included; graph_faults kills nodes with `rosnode kill`. -->
  <test_depend>rostest</test_depend>
  <test_depend>rosnode</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
