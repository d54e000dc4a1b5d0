<?xml version="1.0"?>
<!--
  Planar half-cheetah for cemrl_ros: the URDF twin of models/half_cheetah.xml (MJCF,
  MuJoCo 2.2.2), used for robot_description, tf (robot_state_publisher) and joint
  limits via urdfdom. The MJCF is the source of truth; this file only mirrors it, and
  test/unit/env/test_model_agreement.cpp fails when the two drift apart.

  Units: SI (m, kg, s, rad, N m). Frames: x forward, z up; every leg joint hinges
  about +y.

  Floating base: the MJCF planar root joints (rootx slide, rootz slide, rooty hinge)
  are deliberately NOT modelled here. The simulator node publishes the
  world -> base_link transform itself, so base_link is the URDF root.

  Joints: origin xyz = MJCF body pos of the child (no body rotations in the MJCF);
  limits = MJCF range; effort = motor gear, i.e. the torque at |ctrl| = 1 (ctrlrange
  is [-1, 1]); damping = MJCF joint damping. velocity = 30 rad/s is a nominal value
  that URDF requires; the simulator does not enforce it. The MJCF joint stiffness
  (spring to q = 0) and armature 0.1 have no URDF equivalent and are left out.

  Inertials: mass, centre of mass and inertia tensor are what MuJoCo computes from
  the MJCF geoms (mj_loadXML: body_mass, body_ipos, body_iquat, body_inertia). The
  tensor is given in full about the centre of mass with axes parallel to the link
  frame (rpy 0 0 0), i.e. R(body_iquat) diag(body_inertia) R^T; ixy = iyz = 0
  because the robot is symmetric about the x-z plane.

  Geometry: URDF has no capsule, so each MJCF capsule (radius 0.046) becomes a
  cylinder of length 2 * half-length plus a sphere at each end. The cylinder axis is
  the link z axis turned about y by the MJCF axisangle (MJCF capsules lie along z),
  hence rpy (0, angle, 0); the torso capsule (fromto along x) gets rpy (0, pi/2, 0).
  Sphere centres are geom centre +/- half-length * (sin angle, 0, cos angle).
-->
<robot name="half_cheetah">
  <material name="cheetah">
    <color rgba="0.8 0.6 0.4 1"/>
  </material>

  <!-- ===================================================== torso (+ head) -->
  <!-- MJCF body "torso": torso capsule 4.74466 kg + head capsule 1.61534 kg. -->
  <link name="base_link">
    <inertial>
      <origin xyz="0.152390566038 0 0.025398427673" rpy="0 0 0"/>
      <mass value="6.36"/>
      <inertia ixx="0.025706115996" ixy="0" ixz="-0.0806518906642"
               iyy="0.912877125114" iyz="0" izz="0.893783852027"/>
    </inertial>
    <!-- torso: fromto -0.5 0 0 0.5 0 0 -->
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.046" length="1.0"/></geometry>
      <material name="cheetah"/>
    </visual>
    <visual>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.046"/></geometry>
      <material name="cheetah"/>
    </visual>
    <visual>
      <origin xyz="-0.5 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.046"/></geometry>
      <material name="cheetah"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.046" length="1.0"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.046"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.5 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.046"/></geometry>
    </collision>
    <!-- head: pos 0.6 0 0.1, axisangle 0 1 0 0.87, half-length 0.15 -->
    <visual>
      <origin xyz="0.6 0 0.1" rpy="0 0.87 0"/>
      <geometry><cylinder radius="0.046" length="0.3"/></geometry>
      <material name="cheetah"/>
    </visual>
    <visual>
      <origin xyz="0.714649341 0 0.196723982" rpy="0 0 0"/>
      <geometry><sphere radius="0.046"/></geometry>
      <material name="cheetah"/>
    </visual>
    <visual>
      <origin xyz="0.485350659 0 0.003276018" rpy="0 0 0"/>
      <geometry><sphere radius="0.046"/></geometry>
      <material name="cheetah"/>
    </visual>
    <collision>
      <origin xyz="0.6 0 0.1" rpy="0 0.87 0"/>
      <geometry><cylinder radius="0.046" length="0.3"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.714649341 0 0.196723982" rpy="0 0 0"/>
      <geometry><sphere radius="0.046"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.485350659 0 0.003276018" rpy="0 0 0"/>
      <geometry><sphere radius="0.046"/></geometry>
    </collision>
  </link>

  <!-- ===================================================== back leg -->
  <joint name="bthigh" type="revolute">
    <parent link="base_link"/>
    <child link="bthigh"/>
    <origin xyz="-0.5 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.52" upper="1.05" effort="120" velocity="30"/>
    <dynamics damping="6"/>
  </joint>

  <link name="bthigh">
    <inertial>
      <origin xyz="0.1 0 -0.13" rpy="0 0 0"/>
      <mass value="1.535"/>
      <inertia ixx="0.0110669498074" ixy="0" ixz="0.00734849059723"
               iyy="0.0167514194649" iyz="0" izz="0.00725179728178"/>
    </inertial>
    <!-- pos 0.1 0 -0.13, axisangle 0 1 0 -3.8, half-length 0.145 -->
    <visual>
      <origin xyz="0.1 0 -0.13" rpy="0 -3.8 0"/>
      <geometry><cylinder radius="0.046" length="0.29"/></geometry>
      <material name="cheetah"/>
    </visual>
    <visual>
      <origin xyz="0.188719394 0 -0.244690318" rpy="0 0 0"/>
      <geometry><sphere radius="0.046"/></geometry>
      <material name="cheetah"/>
    </visual>
    <visual>
      <origin xyz="0.011280606 0 -0.015309682" rpy="0 0 0"/>
      <geometry><sphere radius="0.046"/></geometry>
      <material name="cheetah"/>
    </visual>
    <collision>
      <origin xyz="0.1 0 -0.13" rpy="0 -3.8 0"/>
      <geometry><cylinder radius="0.046" length="0.29"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.188719394 0 -0.244690318" rpy="0 0 0"/>
      <geometry><sphere radius="0.046"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.011280606 0 -0.015309682" rpy="0 0 0"/>
      <geometry><sphere radius="0.046"/></geometry>
    </collision>
  </link>

  <joint name="bshin" type="revolute">
    <parent link="bthigh"/>
    <child link="bshin"/>
    <origin xyz="0.16 0 -0.25" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.785" upper="0.785" effort="90" velocity="30"/>
    <dynamics damping="4.5"/>
  </joint>

  <link name="bshin">
    <inertial>
      <origin xyz="-0.14 0 -0.07" rpy="0 0 0"/>
      <mass value="1.581"/>
      <inertia ixx="0.00487263709175" ixy="0" ixz="-0.0065864616024"
               iyy="0.0181932227358" iyz="0" izz="0.0149364983245"/>
    </inertial>
    <!-- pos -0.14 0 -0.07, axisangle 0 1 0 -2.03, half-length 0.15 -->
    <visual>
      <origin xyz="-0.14 0 -0.07" rpy="0 -2.03 0"/>
      <geometry><cylinder radius="0.046" length="0.3"/></geometry>
      <material name="cheetah"/>
    </visual>
    <visual>
      <origin xyz="-0.274460861 0 -0.136485162" rpy="0 0 0"/>
      <geometry><sphere radius="0.046"/></geometry>
      <material name="cheetah"/>
    </visual>
    <visual>
      <origin xyz="-0.005539139 0 -0.003514838" rpy="0 0 0"/>
      <geometry><sphere radius="0.046"/></geometry>
      <material name="cheetah"/>
    </visual>
    <collision>
      <origin xyz="-0.14 0 -0.07" rpy="0 -2.03 0"/>
      <geometry><cylinder radius="0.046" length="0.3"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.274460861 0 -0.136485162" rpy="0 0 0"/>
      <geometry><sphere radius="0.046"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.005539139 0 -0.003514838" rpy="0 0 0"/>
      <geometry><sphere radius="0.046"/></geometry>
    </collision>
  </link>

  <joint name="bfoot" type="revolute">
    <parent link="bshin"/>
    <child link="bfoot"/>
    <origin xyz="-0.28 0 -0.14" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.4" upper="0.785" effort="60" velocity="30"/>
    <dynamics damping="3"/>
  </joint>

  <link name="bfoot">
    <inertial>
      <origin xyz="0.03 0 -0.097" rpy="0 0 0"/>
      <mass value="1.069"/>
      <inertia ixx="0.00583479015065" ixy="0" ixz="0.00131721125963"
               iyy="0.00619933908342" iyz="0" izz="0.00143990805363"/>
    </inertial>
    <!-- pos 0.03 0 -0.097, axisangle 0 1 0 -0.27, half-length 0.094 -->
    <visual>
      <origin xyz="0.03 0 -0.097" rpy="0 -0.27 0"/>
      <geometry><cylinder radius="0.046" length="0.188"/></geometry>
      <material name="cheetah"/>
    </visual>
    <visual>
      <origin xyz="0.004927245 0 -0.006405536" rpy="0 0 0"/>
      <geometry><sphere radius="0.046"/></geometry>
      <material name="cheetah"/>
    </visual>
    <visual>
      <origin xyz="0.055072755 0 -0.187594464" rpy="0 0 0"/>
      <geometry><sphere radius="0.046"/></geometry>
      <material name="cheetah"/>
    </visual>
    <collision>
      <origin xyz="0.03 0 -0.097" rpy="0 -0.27 0"/>
      <geometry><cylinder radius="0.046" length="0.188"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.004927245 0 -0.006405536" rpy="0 0 0"/>
      <geometry><sphere radius="0.046"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.055072755 0 -0.187594464" rpy="0 0 0"/>
      <geometry><sphere radius="0.046"/></geometry>
    </collision>
  </link>

  <!-- ===================================================== front leg -->
  <joint name="fthigh" type="revolute">
    <parent link="base_link"/>
    <child link="fthigh"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="0.7" effort="120" velocity="30"/>
    <dynamics damping="4.5"/>
  </joint>

  <link name="fthigh">
    <inertial>
      <origin xyz="-0.07 0 -0.12" rpy="0 0 0"/>
      <mass value="1.426"/>
      <inertia ixx="0.0106191044104" ixy="0" ixz="-0.00524863682448"
               iyy="0.0136242735169" iyz="0" izz="0.00445733896562"/>
    </inertial>
    <!-- pos -0.07 0 -0.12, axisangle 0 1 0 0.52, half-length 0.133 -->
    <visual>
      <origin xyz="-0.07 0 -0.12" rpy="0 0.52 0"/>
      <geometry><cylinder radius="0.046" length="0.266"/></geometry>
      <material name="cheetah"/>
    </visual>
    <visual>
      <origin xyz="-0.003914942 0 -0.004580049" rpy="0 0 0"/>
      <geometry><sphere radius="0.046"/></geometry>
      <material name="cheetah"/>
    </visual>
    <visual>
      <origin xyz="-0.136085058 0 -0.235419951" rpy="0 0 0"/>
      <geometry><sphere radius="0.046"/></geometry>
      <material name="cheetah"/>
    </visual>
    <collision>
      <origin xyz="-0.07 0 -0.12" rpy="0 0.52 0"/>
      <geometry><cylinder radius="0.046" length="0.266"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.003914942 0 -0.004580049" rpy="0 0 0"/>
      <geometry><sphere radius="0.046"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.136085058 0 -0.235419951" rpy="0 0 0"/>
      <geometry><sphere radius="0.046"/></geometry>
    </collision>
  </link>

  <joint name="fshin" type="revolute">
    <parent link="fthigh"/>
    <child link="fshin"/>
    <origin xyz="-0.14 0 -0.24" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="0.87" effort="60" velocity="30"/>
    <dynamics damping="3"/>
  </joint>

  <link name="fshin">
    <inertial>
      <origin xyz="0.065 0 -0.09" rpy="0 0 0"/>
      <mass value="1.179"/>
      <inertia ixx="0.00587872345723" ixy="0" ixz="0.00320676918948"
               iyy="0.00807259229561" iyz="0" izz="0.00338527076813"/>
    </inertial>
    <!-- pos 0.065 0 -0.09, axisangle 0 1 0 -0.6, half-length 0.106 -->
    <visual>
      <origin xyz="0.065 0 -0.09" rpy="0 -0.6 0"/>
      <geometry><cylinder radius="0.046" length="0.212"/></geometry>
      <material name="cheetah"/>
    </visual>
    <visual>
      <origin xyz="0.005147898 0 -0.002514425" rpy="0 0 0"/>
      <geometry><sphere radius="0.046"/></geometry>
      <material name="cheetah"/>
    </visual>
    <visual>
      <origin xyz="0.124852102 0 -0.177485575" rpy="0 0 0"/>
      <geometry><sphere radius="0.046"/></geometry>
      <material name="cheetah"/>
    </visual>
    <collision>
      <origin xyz="0.065 0 -0.09" rpy="0 -0.6 0"/>
      <geometry><cylinder radius="0.046" length="0.212"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.005147898 0 -0.002514425" rpy="0 0 0"/>
      <geometry><sphere radius="0.046"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.124852102 0 -0.177485575" rpy="0 0 0"/>
      <geometry><sphere radius="0.046"/></geometry>
    </collision>
  </link>

  <joint name="ffoot" type="revolute">
    <parent link="fshin"/>
    <child link="ffoot"/>
    <origin xyz="0.13 0 -0.18" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.5" upper="0.5" effort="30" velocity="30"/>
    <dynamics damping="1.5"/>
  </joint>

  <link name="ffoot">
    <inertial>
      <origin xyz="0.045 0 -0.07" rpy="0 0 0"/>
      <mass value="0.85"/>
      <inertia ixx="0.00257938622878" ixy="0" ixz="0.00118689390931"
               iyy="0.00339138403974" iyz="0" izz="0.00165650602288"/>
    </inertial>
    <!-- pos 0.045 0 -0.07, axisangle 0 1 0 -0.6, half-length 0.07 -->
    <visual>
      <origin xyz="0.045 0 -0.07" rpy="0 -0.6 0"/>
      <geometry><cylinder radius="0.046" length="0.14"/></geometry>
      <material name="cheetah"/>
    </visual>
    <visual>
      <origin xyz="0.005475027 0 -0.012226507" rpy="0 0 0"/>
      <geometry><sphere radius="0.046"/></geometry>
      <material name="cheetah"/>
    </visual>
    <visual>
      <origin xyz="0.084524973 0 -0.127773493" rpy="0 0 0"/>
      <geometry><sphere radius="0.046"/></geometry>
      <material name="cheetah"/>
    </visual>
    <collision>
      <origin xyz="0.045 0 -0.07" rpy="0 -0.6 0"/>
      <geometry><cylinder radius="0.046" length="0.14"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.005475027 0 -0.012226507" rpy="0 0 0"/>
      <geometry><sphere radius="0.046"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.084524973 0 -0.127773493" rpy="0 0 0"/>
      <geometry><sphere radius="0.046"/></geometry>
    </collision>
  </link>
</robot>
