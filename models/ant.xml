<!--
  Ant (quadruped, 3-D) for cemrl_ros, written from ../shared/docs/model_facts.md.
  Units: SI (m, kg, s); angles in degrees in this file (compiler angle="degree"),
  radians in the compiled model. Frames: x forward, z up.

  A torso sphere (r 0.25) on a free joint, at z 0.75, and four legs on the diagonals.
  Leg i points along d_i = (+x+y), (-x+y), (-x-y), (+x-y) for i = 1..4 (counter-
  clockwise from the front left). Each leg has three capsules of r 0.08 on d_i: the
  first (0.2 sqrt 2 = 0.283 m) is welded to the torso (body leg_i, no joint), the
  second (0.283 m) turns about z at the hip (hip_i, +/-30 degrees), the third
  (0.4 sqrt 2 = 0.566 m) about a horizontal axis across the leg at the ankle
  (ankle_i). The ankle axes are chosen so that the facts' ranges fold the lower leg
  down: axis z x d_i with range [30, 70] degrees for legs 1 and 4, axis d_i x z with
  [-70, -30] for legs 2 and 3. Every body frame sits at its joint.

  qpos0 has the legs flat (ankles at 0, outside their range): the joint limits fold
  them in the first steps, as in the classic benchmark. Masses follow from density 5
  and the geom volumes; the URDF twin models/ant.urdf carries the resulting inertials
  and test/unit/env/test_ant_model.cpp checks that the two agree.
-->
<mujoco model="ant">
  <compiler angle="degree" inertiafromgeom="true"/>
  <option timestep="0.01" integrator="RK4" gravity="0 0 -9.81"/>

  <default>
    <joint limited="true" armature="1" damping="1"/>
    <!-- Robot geoms touch the floor only, never each other. -->
    <geom type="capsule" size="0.08" contype="1" conaffinity="0" condim="3" density="5"
          friction="1 0.5 0.5" margin="0.01" rgba="0.8 0.6 0.4 1"/>
    <motor ctrllimited="true" ctrlrange="-1 1"/>
  </default>

  <worldbody>
    <light directional="true" pos="0 0 3" dir="0 0 -1"/>
    <geom name="floor" type="plane" pos="0 0 0" size="40 40 40" conaffinity="1"
          condim="3" rgba="0.8 0.9 0.8 1"/>
    <body name="torso" pos="0 0 0.75">
      <joint name="root" type="free" limited="false" armature="0" damping="0"/>
      <geom name="torso" type="sphere" size="0.25"/>

      <body name="leg_1" pos="0 0 0">
        <geom name="leg_1" fromto="0 0 0 0.2 0.2 0"/>
        <body name="thigh_1" pos="0.2 0.2 0">
          <joint name="hip_1" type="hinge" axis="0 0 1" range="-30 30"/>
          <geom name="thigh_1" fromto="0 0 0 0.2 0.2 0"/>
          <body name="shin_1" pos="0.2 0.2 0">
            <joint name="ankle_1" type="hinge" axis="-1 1 0" range="30 70"/>
            <geom name="shin_1" fromto="0 0 0 0.4 0.4 0"/>
          </body>
        </body>
      </body>

      <body name="leg_2" pos="0 0 0">
        <geom name="leg_2" fromto="0 0 0 -0.2 0.2 0"/>
        <body name="thigh_2" pos="-0.2 0.2 0">
          <joint name="hip_2" type="hinge" axis="0 0 1" range="-30 30"/>
          <geom name="thigh_2" fromto="0 0 0 -0.2 0.2 0"/>
          <body name="shin_2" pos="-0.2 0.2 0">
            <joint name="ankle_2" type="hinge" axis="1 1 0" range="-70 -30"/>
            <geom name="shin_2" fromto="0 0 0 -0.4 0.4 0"/>
          </body>
        </body>
      </body>

      <body name="leg_3" pos="0 0 0">
        <geom name="leg_3" fromto="0 0 0 -0.2 -0.2 0"/>
        <body name="thigh_3" pos="-0.2 -0.2 0">
          <joint name="hip_3" type="hinge" axis="0 0 1" range="-30 30"/>
          <geom name="thigh_3" fromto="0 0 0 -0.2 -0.2 0"/>
          <body name="shin_3" pos="-0.2 -0.2 0">
            <joint name="ankle_3" type="hinge" axis="-1 1 0" range="-70 -30"/>
            <geom name="shin_3" fromto="0 0 0 -0.4 -0.4 0"/>
          </body>
        </body>
      </body>

      <body name="leg_4" pos="0 0 0">
        <geom name="leg_4" fromto="0 0 0 0.2 -0.2 0"/>
        <body name="thigh_4" pos="0.2 -0.2 0">
          <joint name="hip_4" type="hinge" axis="0 0 1" range="-30 30"/>
          <geom name="thigh_4" fromto="0 0 0 0.2 -0.2 0"/>
          <body name="shin_4" pos="0.2 -0.2 0">
            <joint name="ankle_4" type="hinge" axis="1 1 0" range="30 70"/>
            <geom name="shin_4" fromto="0 0 0 0.4 -0.4 0"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="hip_1" joint="hip_1" gear="150"/>
    <motor name="ankle_1" joint="ankle_1" gear="150"/>
    <motor name="hip_2" joint="hip_2" gear="150"/>
    <motor name="ankle_2" joint="ankle_2" gear="150"/>
    <motor name="hip_3" joint="hip_3" gear="150"/>
    <motor name="ankle_3" joint="ankle_3" gear="150"/>
    <motor name="hip_4" joint="hip_4" gear="150"/>
    <motor name="ankle_4" joint="ankle_4" gear="150"/>
  </actuator>
</mujoco>
