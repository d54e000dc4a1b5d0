<!--
  Planar walker2d for cemrl_ros, written from ../shared/docs/model_facts.md.
  Units: SI (m, kg, s); angles in degrees in this file (compiler angle="degree"),
  radians in the compiled model. Frames: x forward, z up.

  The facts give the capsules in world coordinates with the robot standing (torso
  from z 1.45 to 1.05, thigh 1.05 to 0.6, leg 0.6 to 0.1, foot along x at z 0.1).
  This file uses local coordinates: every body frame sits at its joint, so the body
  pos is the joint's offset from the parent's joint. The torso body is at z 1.25 (the
  middle of the torso capsule); rootz has ref 1.25, so qpos[rootz] is the height of the
  torso frame above the floor (what the healthy check reads) and qpos[rooty] the torso
  angle.

  Leg hinges turn about -y: a negative angle swings the child backwards (thigh and leg
  ranges [-150, 0] degrees), the foot points forward (+x). The left leg is the right
  leg's copy in the same plane (a planar model has no lateral offset); only its foot
  friction differs (1.9 instead of 0.9).

  Masses follow from density 1000 and the capsule volumes (no explicit masses in the
  facts); the URDF twin models/walker2d.urdf carries the resulting inertials and
  test/unit/env/test_walker2d_model.cpp checks that the two agree.
-->
<mujoco model="walker2d">
  <compiler angle="degree" inertiafromgeom="true"/>
  <option timestep="0.002" integrator="RK4" gravity="0 0 -9.81"/>

  <default>
    <joint limited="true" armature="0.01" damping="0.1"/>
    <!-- contype 1 / conaffinity 0 on the robot and conaffinity 1 on the floor:
         robot geoms touch the floor only, never each other. -->
    <geom type="capsule" contype="1" conaffinity="0" condim="3" density="1000"
          friction="0.9 0.1 0.1" rgba="0.8 0.6 0.4 1"/>
    <motor ctrllimited="true" ctrlrange="-1 1"/>
  </default>

  <worldbody>
    <light directional="true" pos="0 0 3" dir="0 0 -1"/>
    <geom name="floor" type="plane" pos="0 0 0" size="40 40 40" conaffinity="1"
          rgba="0.8 0.9 0.8 1"/>
    <body name="torso" pos="0 0 1.25">
      <joint name="rootx" type="slide" axis="1 0 0" limited="false"
             armature="0" damping="0" stiffness="0"/>
      <joint name="rootz" type="slide" axis="0 0 1" limited="false" ref="1.25"
             armature="0" damping="0" stiffness="0"/>
      <joint name="rooty" type="hinge" axis="0 1 0" limited="false"
             armature="0" damping="0" stiffness="0"/>
      <geom name="torso" fromto="0 0 0.2 0 0 -0.2" size="0.05"/>

      <body name="thigh" pos="0 0 -0.2">
        <joint name="thigh_joint" type="hinge" axis="0 -1 0" range="-150 0"/>
        <geom name="thigh" fromto="0 0 0 0 0 -0.45" size="0.05"/>
        <body name="leg" pos="0 0 -0.45">
          <joint name="leg_joint" type="hinge" axis="0 -1 0" range="-150 0"/>
          <geom name="leg" fromto="0 0 0 0 0 -0.5" size="0.04"/>
          <body name="foot" pos="0 0 -0.5">
            <joint name="foot_joint" type="hinge" axis="0 -1 0" range="-45 45"/>
            <geom name="foot" fromto="0 0 0 0.2 0 0" size="0.06"/>
          </body>
        </body>
      </body>

      <body name="thigh_left" pos="0 0 -0.2">
        <joint name="thigh_left_joint" type="hinge" axis="0 -1 0" range="-150 0"/>
        <geom name="thigh_left" fromto="0 0 0 0 0 -0.45" size="0.05" rgba="0.7 0.3 0.6 1"/>
        <body name="leg_left" pos="0 0 -0.45">
          <joint name="leg_left_joint" type="hinge" axis="0 -1 0" range="-150 0"/>
          <geom name="leg_left" fromto="0 0 0 0 0 -0.5" size="0.04" rgba="0.7 0.3 0.6 1"/>
          <body name="foot_left" pos="0 0 -0.5">
            <joint name="foot_left_joint" type="hinge" axis="0 -1 0" range="-45 45"/>
            <geom name="foot_left" fromto="0 0 0 0.2 0 0" size="0.06"
                  friction="1.9 0.1 0.1" rgba="0.7 0.3 0.6 1"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="thigh_joint" joint="thigh_joint" gear="100"/>
    <motor name="leg_joint" joint="leg_joint" gear="100"/>
    <motor name="foot_joint" joint="foot_joint" gear="100"/>
    <motor name="thigh_left_joint" joint="thigh_left_joint" gear="100"/>
    <motor name="leg_left_joint" joint="leg_left_joint" gear="100"/>
    <motor name="foot_left_joint" joint="foot_left_joint" gear="100"/>
  </actuator>
</mujoco>
