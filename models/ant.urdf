<?xml version="1.0"?>
<!--
  Ant (quadruped) for cemrl_ros: the URDF twin of models/ant.xml (MJCF, MuJoCo 2.2.2),
  for robot_description, tf (robot_state_publisher) and joint limits via urdfdom. The
  MJCF is the source of truth; test/unit/env/test_ant_model.cpp fails when the two
  drift apart.

  Units: SI (m, kg, s, rad, N m). Frames: x forward, z up.

  Floating base: the MJCF free joint of the torso is not modelled; the simulator node
  publishes world -> base_link (the torso) itself.

  Links: base_link (torso sphere); per leg i = 1..4 leg_i (the first capsule, welded to
  the torso: a fixed joint leg_i_weld), thigh_i (after hip_i, about z) and shin_i
  (after ankle_i, about the horizontal axis across the leg).

  Joints: origin xyz = MJCF body pos of the child (every MJCF body frame sits at its
  joint, no body rotations); axis = MJCF joint axis (unit length); limits = MJCF
  range in radians; effort = motor gear 150 (the torque at |ctrl| = 1, ctrlrange
  [-1, 1]); damping = MJCF joint damping. velocity = 30 rad/s is a nominal value that
  URDF requires. The MJCF armature (1) has no URDF equivalent.

  Inertials: what MuJoCo computes from the MJCF geoms at density 5, the tensor in full
  about the centre of mass with axes parallel to the link frame.

  Geometry: the torso sphere is a sphere; each MJCF capsule becomes a cylinder of
  length 2 * half-length along the capsule axis (rpy turns the link z axis onto it)
  plus a sphere at each end.
-->
<robot name="ant">
  <material name="ant">
    <color rgba="0.8 0.6 0.4 1"/>
  </material>

  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.327249234749"/>
      <inertia ixx="0.00818123086872" ixy="0" ixz="0"
               iyy="0.00818123086872" iyz="0" izz="0.00818123086872"/>
    </inertial>
    <!-- geom torso -->
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.25"/></geometry>
      <material name="ant"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.25"/></geometry>
    </collision>
  </link>

  <joint name="leg_1_weld" type="fixed">
    <parent link="base_link"/>
    <child link="leg_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>

  <link name="leg_1">
    <inertial>
      <origin xyz="0.1 0.1 0" rpy="0 0 0"/>
      <mass value="0.0391577537285"/>
      <inertia ixx="0.000343203990626" ixy="-0.000224762092567" ixz="0"
               iyy="0.000343203990626" iyz="0" izz="0.000567966083193"/>
    </inertial>
    <!-- geom leg_1 -->
    <visual>
      <origin xyz="0.1 0.1 0" rpy="0 1.5707963267949 0.785398163397448"/>
      <geometry><cylinder radius="0.08" length="0.282842712475"/></geometry>
      <material name="ant"/>
    </visual>
    <visual>
      <origin xyz="0.2 0.2 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
      <material name="ant"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
      <material name="ant"/>
    </visual>
    <collision>
      <origin xyz="0.1 0.1 0" rpy="0 1.5707963267949 0.785398163397448"/>
      <geometry><cylinder radius="0.08" length="0.282842712475"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.2 0.2 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
  </link>

  <joint name="hip_1" type="revolute">
    <parent link="leg_1"/>
    <child link="thigh_1"/>
    <origin xyz="0.2 0.2 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.5235987755982988" upper="0.5235987755982988" effort="150" velocity="30"/>
    <dynamics damping="1"/>
  </joint>

  <link name="thigh_1">
    <inertial>
      <origin xyz="0.1 0.1 0" rpy="0 0 0"/>
      <mass value="0.0391577537285"/>
      <inertia ixx="0.000343203990626" ixy="-0.000224762092567" ixz="0"
               iyy="0.000343203990626" iyz="0" izz="0.000567966083193"/>
    </inertial>
    <!-- geom thigh_1 -->
    <visual>
      <origin xyz="0.1 0.1 0" rpy="0 1.5707963267949 0.785398163397448"/>
      <geometry><cylinder radius="0.08" length="0.282842712475"/></geometry>
      <material name="ant"/>
    </visual>
    <visual>
      <origin xyz="0.2 0.2 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
      <material name="ant"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
      <material name="ant"/>
    </visual>
    <collision>
      <origin xyz="0.1 0.1 0" rpy="0 1.5707963267949 0.785398163397448"/>
      <geometry><cylinder radius="0.08" length="0.282842712475"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.2 0.2 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
  </link>

  <joint name="ankle_1" type="revolute">
    <parent link="thigh_1"/>
    <child link="shin_1"/>
    <origin xyz="0.2 0.2 0" rpy="0 0 0"/>
    <axis xyz="-0.7071067811865475 0.7071067811865475 0"/>
    <limit lower="0.5235987755982988" upper="1.221730476396031" effort="150" velocity="30"/>
    <dynamics damping="1"/>
  </joint>

  <link name="shin_1">
    <inertial>
      <origin xyz="0.2 0.2 0" rpy="0 0 0"/>
      <mass value="0.0675922045327"/>
      <inertia ixx="0.00144211140034" ixy="-0.0012326792597" ixz="0"
               iyy="0.00144211140034" iyz="0" izz="0.00267479066004"/>
    </inertial>
    <!-- geom shin_1 -->
    <visual>
      <origin xyz="0.2 0.2 0" rpy="0 1.5707963267949 0.785398163397448"/>
      <geometry><cylinder radius="0.08" length="0.565685424949"/></geometry>
      <material name="ant"/>
    </visual>
    <visual>
      <origin xyz="0.4 0.4 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
      <material name="ant"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
      <material name="ant"/>
    </visual>
    <collision>
      <origin xyz="0.2 0.2 0" rpy="0 1.5707963267949 0.785398163397448"/>
      <geometry><cylinder radius="0.08" length="0.565685424949"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.4 0.4 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
  </link>

  <joint name="leg_2_weld" type="fixed">
    <parent link="base_link"/>
    <child link="leg_2"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>

  <link name="leg_2">
    <inertial>
      <origin xyz="-0.1 0.1 0" rpy="0 0 0"/>
      <mass value="0.0391577537285"/>
      <inertia ixx="0.000343203990626" ixy="0.000224762092567" ixz="0"
               iyy="0.000343203990626" iyz="0" izz="0.000567966083193"/>
    </inertial>
    <!-- geom leg_2 -->
    <visual>
      <origin xyz="-0.1 0.1 0" rpy="0 1.5707963267949 -0.785398163397448"/>
      <geometry><cylinder radius="0.08" length="0.282842712475"/></geometry>
      <material name="ant"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
      <material name="ant"/>
    </visual>
    <visual>
      <origin xyz="-0.2 0.2 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
      <material name="ant"/>
    </visual>
    <collision>
      <origin xyz="-0.1 0.1 0" rpy="0 1.5707963267949 -0.785398163397448"/>
      <geometry><cylinder radius="0.08" length="0.282842712475"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.2 0.2 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
  </link>

  <joint name="hip_2" type="revolute">
    <parent link="leg_2"/>
    <child link="thigh_2"/>
    <origin xyz="-0.2 0.2 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.5235987755982988" upper="0.5235987755982988" effort="150" velocity="30"/>
    <dynamics damping="1"/>
  </joint>

  <link name="thigh_2">
    <inertial>
      <origin xyz="-0.1 0.1 0" rpy="0 0 0"/>
      <mass value="0.0391577537285"/>
      <inertia ixx="0.000343203990626" ixy="0.000224762092567" ixz="0"
               iyy="0.000343203990626" iyz="0" izz="0.000567966083193"/>
    </inertial>
    <!-- geom thigh_2 -->
    <visual>
      <origin xyz="-0.1 0.1 0" rpy="0 1.5707963267949 -0.785398163397448"/>
      <geometry><cylinder radius="0.08" length="0.282842712475"/></geometry>
      <material name="ant"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
      <material name="ant"/>
    </visual>
    <visual>
      <origin xyz="-0.2 0.2 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
      <material name="ant"/>
    </visual>
    <collision>
      <origin xyz="-0.1 0.1 0" rpy="0 1.5707963267949 -0.785398163397448"/>
      <geometry><cylinder radius="0.08" length="0.282842712475"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.2 0.2 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
  </link>

  <joint name="ankle_2" type="revolute">
    <parent link="thigh_2"/>
    <child link="shin_2"/>
    <origin xyz="-0.2 0.2 0" rpy="0 0 0"/>
    <axis xyz="0.7071067811865475 0.7071067811865475 0"/>
    <limit lower="-1.221730476396031" upper="-0.5235987755982988" effort="150" velocity="30"/>
    <dynamics damping="1"/>
  </joint>

  <link name="shin_2">
    <inertial>
      <origin xyz="-0.2 0.2 0" rpy="0 0 0"/>
      <mass value="0.0675922045327"/>
      <inertia ixx="0.00144211140034" ixy="0.0012326792597" ixz="0"
               iyy="0.00144211140034" iyz="0" izz="0.00267479066004"/>
    </inertial>
    <!-- geom shin_2 -->
    <visual>
      <origin xyz="-0.2 0.2 0" rpy="0 1.5707963267949 -0.785398163397448"/>
      <geometry><cylinder radius="0.08" length="0.565685424949"/></geometry>
      <material name="ant"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
      <material name="ant"/>
    </visual>
    <visual>
      <origin xyz="-0.4 0.4 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
      <material name="ant"/>
    </visual>
    <collision>
      <origin xyz="-0.2 0.2 0" rpy="0 1.5707963267949 -0.785398163397448"/>
      <geometry><cylinder radius="0.08" length="0.565685424949"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.4 0.4 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
  </link>

  <joint name="leg_3_weld" type="fixed">
    <parent link="base_link"/>
    <child link="leg_3"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>

  <link name="leg_3">
    <inertial>
      <origin xyz="-0.1 -0.1 0" rpy="0 0 0"/>
      <mass value="0.0391577537285"/>
      <inertia ixx="0.000343203990626" ixy="-0.000224762092567" ixz="0"
               iyy="0.000343203990626" iyz="0" izz="0.000567966083193"/>
    </inertial>
    <!-- geom leg_3 -->
    <visual>
      <origin xyz="-0.1 -0.1 0" rpy="0 1.5707963267949 0.785398163397448"/>
      <geometry><cylinder radius="0.08" length="0.282842712475"/></geometry>
      <material name="ant"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
      <material name="ant"/>
    </visual>
    <visual>
      <origin xyz="-0.2 -0.2 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
      <material name="ant"/>
    </visual>
    <collision>
      <origin xyz="-0.1 -0.1 0" rpy="0 1.5707963267949 0.785398163397448"/>
      <geometry><cylinder radius="0.08" length="0.282842712475"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.2 -0.2 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
  </link>

  <joint name="hip_3" type="revolute">
    <parent link="leg_3"/>
    <child link="thigh_3"/>
    <origin xyz="-0.2 -0.2 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.5235987755982988" upper="0.5235987755982988" effort="150" velocity="30"/>
    <dynamics damping="1"/>
  </joint>

  <link name="thigh_3">
    <inertial>
      <origin xyz="-0.1 -0.1 0" rpy="0 0 0"/>
      <mass value="0.0391577537285"/>
      <inertia ixx="0.000343203990626" ixy="-0.000224762092567" ixz="0"
               iyy="0.000343203990626" iyz="0" izz="0.000567966083193"/>
    </inertial>
    <!-- geom thigh_3 -->
    <visual>
      <origin xyz="-0.1 -0.1 0" rpy="0 1.5707963267949 0.785398163397448"/>
      <geometry><cylinder radius="0.08" length="0.282842712475"/></geometry>
      <material name="ant"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
      <material name="ant"/>
    </visual>
    <visual>
      <origin xyz="-0.2 -0.2 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
      <material name="ant"/>
    </visual>
    <collision>
      <origin xyz="-0.1 -0.1 0" rpy="0 1.5707963267949 0.785398163397448"/>
      <geometry><cylinder radius="0.08" length="0.282842712475"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.2 -0.2 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
  </link>

  <joint name="ankle_3" type="revolute">
    <parent link="thigh_3"/>
    <child link="shin_3"/>
    <origin xyz="-0.2 -0.2 0" rpy="0 0 0"/>
    <axis xyz="-0.7071067811865475 0.7071067811865475 0"/>
    <limit lower="-1.221730476396031" upper="-0.5235987755982988" effort="150" velocity="30"/>
    <dynamics damping="1"/>
  </joint>

  <link name="shin_3">
    <inertial>
      <origin xyz="-0.2 -0.2 0" rpy="0 0 0"/>
      <mass value="0.0675922045327"/>
      <inertia ixx="0.00144211140034" ixy="-0.0012326792597" ixz="0"
               iyy="0.00144211140034" iyz="0" izz="0.00267479066004"/>
    </inertial>
    <!-- geom shin_3 -->
    <visual>
      <origin xyz="-0.2 -0.2 0" rpy="0 1.5707963267949 0.785398163397448"/>
      <geometry><cylinder radius="0.08" length="0.565685424949"/></geometry>
      <material name="ant"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
      <material name="ant"/>
    </visual>
    <visual>
      <origin xyz="-0.4 -0.4 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
      <material name="ant"/>
    </visual>
    <collision>
      <origin xyz="-0.2 -0.2 0" rpy="0 1.5707963267949 0.785398163397448"/>
      <geometry><cylinder radius="0.08" length="0.565685424949"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.4 -0.4 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
  </link>

  <joint name="leg_4_weld" type="fixed">
    <parent link="base_link"/>
    <child link="leg_4"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>

  <link name="leg_4">
    <inertial>
      <origin xyz="0.1 -0.1 0" rpy="0 0 0"/>
      <mass value="0.0391577537285"/>
      <inertia ixx="0.000343203990626" ixy="0.000224762092567" ixz="0"
               iyy="0.000343203990626" iyz="0" izz="0.000567966083193"/>
    </inertial>
    <!-- geom leg_4 -->
    <visual>
      <origin xyz="0.1 -0.1 0" rpy="0 1.5707963267949 -0.785398163397448"/>
      <geometry><cylinder radius="0.08" length="0.282842712475"/></geometry>
      <material name="ant"/>
    </visual>
    <visual>
      <origin xyz="0.2 -0.2 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
      <material name="ant"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
      <material name="ant"/>
    </visual>
    <collision>
      <origin xyz="0.1 -0.1 0" rpy="0 1.5707963267949 -0.785398163397448"/>
      <geometry><cylinder radius="0.08" length="0.282842712475"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.2 -0.2 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
  </link>

  <joint name="hip_4" type="revolute">
    <parent link="leg_4"/>
    <child link="thigh_4"/>
    <origin xyz="0.2 -0.2 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.5235987755982988" upper="0.5235987755982988" effort="150" velocity="30"/>
    <dynamics damping="1"/>
  </joint>

  <link name="thigh_4">
    <inertial>
      <origin xyz="0.1 -0.1 0" rpy="0 0 0"/>
      <mass value="0.0391577537285"/>
      <inertia ixx="0.000343203990626" ixy="0.000224762092567" ixz="0"
               iyy="0.000343203990626" iyz="0" izz="0.000567966083193"/>
    </inertial>
    <!-- geom thigh_4 -->
    <visual>
      <origin xyz="0.1 -0.1 0" rpy="0 1.5707963267949 -0.785398163397448"/>
      <geometry><cylinder radius="0.08" length="0.282842712475"/></geometry>
      <material name="ant"/>
    </visual>
    <visual>
      <origin xyz="0.2 -0.2 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
      <material name="ant"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
      <material name="ant"/>
    </visual>
    <collision>
      <origin xyz="0.1 -0.1 0" rpy="0 1.5707963267949 -0.785398163397448"/>
      <geometry><cylinder radius="0.08" length="0.282842712475"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.2 -0.2 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
  </link>

  <joint name="ankle_4" type="revolute">
    <parent link="thigh_4"/>
    <child link="shin_4"/>
    <origin xyz="0.2 -0.2 0" rpy="0 0 0"/>
    <axis xyz="0.7071067811865475 0.7071067811865475 0"/>
    <limit lower="0.5235987755982988" upper="1.221730476396031" effort="150" velocity="30"/>
    <dynamics damping="1"/>
  </joint>

  <link name="shin_4">
    <inertial>
      <origin xyz="0.2 -0.2 0" rpy="0 0 0"/>
      <mass value="0.0675922045327"/>
      <inertia ixx="0.00144211140034" ixy="0.0012326792597" ixz="0"
               iyy="0.00144211140034" iyz="0" izz="0.00267479066004"/>
    </inertial>
    <!-- geom shin_4 -->
    <visual>
      <origin xyz="0.2 -0.2 0" rpy="0 1.5707963267949 -0.785398163397448"/>
      <geometry><cylinder radius="0.08" length="0.565685424949"/></geometry>
      <material name="ant"/>
    </visual>
    <visual>
      <origin xyz="0.4 -0.4 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
      <material name="ant"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
      <material name="ant"/>
    </visual>
    <collision>
      <origin xyz="0.2 -0.2 0" rpy="0 1.5707963267949 -0.785398163397448"/>
      <geometry><cylinder radius="0.08" length="0.565685424949"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.4 -0.4 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
  </link>
</robot>
