<?xml version="1.0"?>
<!--
  Planar walker2d for cemrl_ros: the URDF twin of models/walker2d.xml (MJCF, MuJoCo
  2.2.2), for robot_description, tf (robot_state_publisher) and joint limits via
  urdfdom. The MJCF is the source of truth; test/unit/env/test_walker2d_model.cpp fails
  when the two drift apart.

  Units: SI (m, kg, s, rad, N m). Frames: x forward, z up; every leg joint hinges about
  -y (a negative angle swings the child backwards), as in the MJCF.

  Floating base: the MJCF planar root joints (rootx, rootz slides, rooty hinge) are not
  modelled; the simulator node publishes world -> base_link (the torso) itself.

  Joints: origin xyz = MJCF body pos of the child (every MJCF body frame sits at its
  joint, no body rotations); limits = MJCF range in radians; effort = motor gear (the
  torque at |ctrl| = 1, ctrlrange [-1, 1]); damping = MJCF joint damping. velocity =
  30 rad/s is a nominal value that URDF requires; the simulator does not enforce it.
  The MJCF armature (0.01) has no URDF equivalent.

  Inertials: what MuJoCo computes from the MJCF geoms at density 1000 (body_mass,
  body_ipos, body_iquat, body_inertia), the tensor in full about the centre of mass
  with axes parallel to the link frame.

  Geometry: each MJCF capsule becomes a cylinder of length 2 * half-length along the
  capsule axis (rpy turns the link z axis onto it) plus a sphere at each end.
  The left leg (thigh_left, leg_left, foot_left) lies in the same plane as the right.
-->
<robot name="walker2d">
  <material name="walker">
    <color rgba="0.8 0.6 0.4 1"/>
  </material>

  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="3.66519142919"/>
      <inertia ixx="0.0692459380729" ixy="0" ixz="0"
               iyy="0.0692459380729" iyz="0" izz="0.00445058959259"/>
    </inertial>
    <!-- geom torso -->
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.4"/></geometry>
      <material name="walker"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.2" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
      <material name="walker"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
      <material name="walker"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.4"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.2" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
    </collision>
  </link>

  <joint name="thigh_joint" type="revolute">
    <parent link="base_link"/>
    <child link="thigh"/>
    <origin xyz="0 0 -0.2" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.617993877991494" upper="0" effort="100" velocity="30"/>
    <dynamics damping="0.1"/>
  </joint>

  <link name="thigh">
    <inertial>
      <origin xyz="0 0 -0.225" rpy="0 0 0"/>
      <mass value="4.05789051089"/>
      <inertia ixx="0.0932987568269" ixy="0" ixz="0"
               iyy="0.0932987568269" iyz="0" izz="0.00494146344471"/>
    </inertial>
    <!-- geom thigh -->
    <visual>
      <origin xyz="0 0 -0.225" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.45"/></geometry>
      <material name="walker"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
      <material name="walker"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.45" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
      <material name="walker"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.225" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.45"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 -0.45" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
    </collision>
  </link>

  <joint name="leg_joint" type="revolute">
    <parent link="thigh"/>
    <child link="leg"/>
    <origin xyz="0 0 -0.45" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.617993877991494" upper="0" effort="100" velocity="30"/>
    <dynamics damping="0.1"/>
  </joint>

  <link name="leg">
    <inertial>
      <origin xyz="0 0 -0.25" rpy="0 0 0"/>
      <mass value="2.78135669598"/>
      <inertia ixx="0.0723025401732" ixy="0" ixz="0"
               iyy="0.0723025401732" iyz="0" izz="0.00218219214509"/>
    </inertial>
    <!-- geom leg -->
    <visual>
      <origin xyz="0 0 -0.25" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.5"/></geometry>
      <material name="walker"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.04"/></geometry>
      <material name="walker"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.5" rpy="0 0 0"/>
      <geometry><sphere radius="0.04"/></geometry>
      <material name="walker"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.25" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.5"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.04"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 -0.5" rpy="0 0 0"/>
      <geometry><sphere radius="0.04"/></geometry>
    </collision>
  </link>

  <joint name="foot_joint" type="revolute">
    <parent link="leg"/>
    <child link="foot"/>
    <origin xyz="0 0 -0.5" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.7853981633974483" upper="0.7853981633974483" effort="100" velocity="30"/>
    <dynamics damping="0.1"/>
  </joint>

  <link name="foot">
    <inertial>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <mass value="3.16672539482"/>
      <inertia ixx="0.00537438538435" ixy="0" ixz="0"
               iyy="0.0239977466348" iyz="0" izz="0.0239977466348"/>
    </inertial>
    <!-- geom foot -->
    <visual>
      <origin xyz="0.1 0 0" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.06" length="0.2"/></geometry>
      <material name="walker"/>
    </visual>
    <visual>
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
      <material name="walker"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
      <material name="walker"/>
    </visual>
    <collision>
      <origin xyz="0.1 0 0" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.06" length="0.2"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
  </link>

  <joint name="thigh_left_joint" type="revolute">
    <parent link="base_link"/>
    <child link="thigh_left"/>
    <origin xyz="0 0 -0.2" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.617993877991494" upper="0" effort="100" velocity="30"/>
    <dynamics damping="0.1"/>
  </joint>

  <link name="thigh_left">
    <inertial>
      <origin xyz="0 0 -0.225" rpy="0 0 0"/>
      <mass value="4.05789051089"/>
      <inertia ixx="0.0932987568269" ixy="0" ixz="0"
               iyy="0.0932987568269" iyz="0" izz="0.00494146344471"/>
    </inertial>
    <!-- geom thigh_left -->
    <visual>
      <origin xyz="0 0 -0.225" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.45"/></geometry>
      <material name="walker"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
      <material name="walker"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.45" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
      <material name="walker"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.225" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.45"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 -0.45" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
    </collision>
  </link>

  <joint name="leg_left_joint" type="revolute">
    <parent link="thigh_left"/>
    <child link="leg_left"/>
    <origin xyz="0 0 -0.45" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.617993877991494" upper="0" effort="100" velocity="30"/>
    <dynamics damping="0.1"/>
  </joint>

  <link name="leg_left">
    <inertial>
      <origin xyz="0 0 -0.25" rpy="0 0 0"/>
      <mass value="2.78135669598"/>
      <inertia ixx="0.0723025401732" ixy="0" ixz="0"
               iyy="0.0723025401732" iyz="0" izz="0.00218219214509"/>
    </inertial>
    <!-- geom leg_left -->
    <visual>
      <origin xyz="0 0 -0.25" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.5"/></geometry>
      <material name="walker"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.04"/></geometry>
      <material name="walker"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.5" rpy="0 0 0"/>
      <geometry><sphere radius="0.04"/></geometry>
      <material name="walker"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.25" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.5"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.04"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 -0.5" rpy="0 0 0"/>
      <geometry><sphere radius="0.04"/></geometry>
    </collision>
  </link>

  <joint name="foot_left_joint" type="revolute">
    <parent link="leg_left"/>
    <child link="foot_left"/>
    <origin xyz="0 0 -0.5" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.7853981633974483" upper="0.7853981633974483" effort="100" velocity="30"/>
    <dynamics damping="0.1"/>
  </joint>

  <link name="foot_left">
    <inertial>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <mass value="3.16672539482"/>
      <inertia ixx="0.00537438538435" ixy="0" ixz="0"
               iyy="0.0239977466348" iyz="0" izz="0.0239977466348"/>
    </inertial>
    <!-- geom foot_left -->
    <visual>
      <origin xyz="0.1 0 0" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.06" length="0.2"/></geometry>
      <material name="walker"/>
    </visual>
    <visual>
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
      <material name="walker"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
      <material name="walker"/>
    </visual>
    <collision>
      <origin xyz="0.1 0 0" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.06" length="0.2"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
  </link>
</robot>
