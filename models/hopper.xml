<!--
  Planar hopper for cemrl_ros, written from ../shared/docs/model_facts.md: walker2d's
  right leg (same capsules, same joint ranges) with a longer foot (x from -0.13 to
  0.26 at z 0.1, friction 2.0), joint defaults armature 1 and damping 1, three motors
  of gear 200. Units: SI (m, kg, s); angles in degrees in this file, radians in the
  compiled model. Frames: x forward, z up.

  Local coordinates: every body frame sits at its joint. The torso body is at z 1.25
  (the middle of the torso capsule, which runs from z 1.45 to 1.05); rootz has ref
  1.25, so qpos[rootz] is the torso frame's height (the healthy check reads it) and
  qpos[rooty] the torso angle. Leg hinges turn about -y, as in walker2d.xml.

  Masses follow from density 1000 and the capsule volumes; the URDF twin
  models/hopper.urdf carries the resulting inertials and
  test/unit/env/test_hopper_model.cpp checks that the two agree.
-->
<mujoco model="hopper">
  <compiler angle="degree" inertiafromgeom="true"/>
  <option timestep="0.002" integrator="RK4" gravity="0 0 -9.81"/>

  <default>
    <joint limited="true" armature="1" damping="1"/>
    <!-- Robot geoms touch the floor only, never each other. -->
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
            <geom name="foot" fromto="-0.13 0 0 0.26 0 0" size="0.06" friction="2 0.1 0.1"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="thigh_joint" joint="thigh_joint" gear="200"/>
    <motor name="leg_joint" joint="leg_joint" gear="200"/>
    <motor name="foot_joint" joint="foot_joint" gear="200"/>
  </actuator>
</mujoco>
