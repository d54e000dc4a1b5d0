<!--
  Planar half-cheetah for cemrl_ros, written from ../shared/docs/model_facts.md.
  Units: SI (m, kg, s, rad). Frames: x forward, z up, joints hinge about y.
  Body masses are set per geom so the total is exactly 14 kg (torso 6.36 split
  between the torso and head capsules by volume); inertias follow from the geoms.
  The URDF twin is models/half_cheetah.urdf; test/unit/env/test_model_agreement.cpp
  checks that the two agree.
-->
<mujoco model="half_cheetah">
  <compiler angle="radian" inertiafromgeom="true"/>
  <option timestep="0.01" integrator="Euler" gravity="0 0 -9.81"/>
  <size nstack="300000"/>

  <default>
    <joint limited="true" armature="0.1" damping="0.01" stiffness="8"
           solimplimit="0 0.8 0.03" solreflimit="0.02 1"/>
    <!-- contype 1 / conaffinity 0 on the robot and conaffinity 1 on the floor:
         robot geoms touch the floor only, never each other. -->
    <geom type="capsule" size="0.046" contype="1" conaffinity="0" condim="3"
          friction="0.4 0.1 0.1" solimp="0 0.8 0.01" solref="0.02 1"
          rgba="0.8 0.6 0.4 1"/>
    <motor ctrllimited="true" ctrlrange="-1 1"/>
  </default>

  <worldbody>
    <light directional="true" pos="0 0 3" dir="0 0 -1"/>
    <!-- A plane collides everywhere; size only matters for rendering. -->
    <geom name="floor" type="plane" pos="0 0 0" size="40 40 40" conaffinity="1"
          rgba="0.8 0.9 0.8 1"/>
    <body name="torso" pos="0 0 0.7">
      <joint name="rootx" type="slide" axis="1 0 0" limited="false"
             armature="0" damping="0" stiffness="0"/>
      <joint name="rootz" type="slide" axis="0 0 1" limited="false"
             armature="0" damping="0" stiffness="0"/>
      <joint name="rooty" type="hinge" axis="0 1 0" limited="false"
             armature="0" damping="0" stiffness="0"/>
      <geom name="torso" fromto="-0.5 0 0 0.5 0 0" mass="4.74466"/>
      <geom name="head" pos="0.6 0 0.1" axisangle="0 1 0 0.87" size="0.046 0.15"
            mass="1.61534"/>
      <body name="bthigh" pos="-0.5 0 0">
        <joint name="bthigh" type="hinge" axis="0 1 0" range="-0.52 1.05"
               stiffness="240" damping="6"/>
        <geom name="bthigh" pos="0.1 0 -0.13" axisangle="0 1 0 -3.8"
              size="0.046 0.145" mass="1.535"/>
        <body name="bshin" pos="0.16 0 -0.25">
          <joint name="bshin" type="hinge" axis="0 1 0" range="-0.785 0.785"
                 stiffness="180" damping="4.5"/>
          <geom name="bshin" pos="-0.14 0 -0.07" axisangle="0 1 0 -2.03"
                size="0.046 0.15" mass="1.581"/>
          <body name="bfoot" pos="-0.28 0 -0.14">
            <joint name="bfoot" type="hinge" axis="0 1 0" range="-0.4 0.785"
                   stiffness="120" damping="3"/>
            <geom name="bfoot" pos="0.03 0 -0.097" axisangle="0 1 0 -0.27"
                  size="0.046 0.094" mass="1.069"/>
          </body>
        </body>
      </body>
      <body name="fthigh" pos="0.5 0 0">
        <joint name="fthigh" type="hinge" axis="0 1 0" range="-1 0.7"
               stiffness="180" damping="4.5"/>
        <geom name="fthigh" pos="-0.07 0 -0.12" axisangle="0 1 0 0.52"
              size="0.046 0.133" mass="1.426"/>
        <body name="fshin" pos="-0.14 0 -0.24">
          <joint name="fshin" type="hinge" axis="0 1 0" range="-1.2 0.87"
                 stiffness="120" damping="3"/>
          <geom name="fshin" pos="0.065 0 -0.09" axisangle="0 1 0 -0.6"
                size="0.046 0.106" mass="1.179"/>
          <body name="ffoot" pos="0.13 0 -0.18">
            <joint name="ffoot" type="hinge" axis="0 1 0" range="-0.5 0.5"
                   stiffness="60" damping="1.5"/>
            <geom name="ffoot" pos="0.045 0 -0.07" axisangle="0 1 0 -0.6"
                  size="0.046 0.07" mass="0.85"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="bthigh" joint="bthigh" gear="120"/>
    <motor name="bshin" joint="bshin" gear="90"/>
    <motor name="bfoot" joint="bfoot" gear="60"/>
    <motor name="fthigh" joint="fthigh" gear="120"/>
    <motor name="fshin" joint="fshin" gear="60"/>
    <motor name="ffoot" joint="ffoot" gear="30"/>
  </actuator>
</mujoco>
