<launch>
  <!-- The main job: the non-stationary half-cheetah in real time, headless. The goal
       velocity changes under the robot; the log prints goal velocity, actual velocity and
       reward. Until a trained policy ships, an open-loop gait (gait_node) drives it. -->
  <arg name="ns" default="/" doc="namespace of this robot, e.g. cheetah_1 (/: none)"/>
  <arg name="config" default="$(find cemrl_ros)/config/cheetah_non_stationary_vel.yaml" doc="YAML config file"/>
  <arg name="trigger" default="time" doc="when the task changes: time (every 100-300 steps, visible at once), location (landmarks every 10-15 m, as in training), none, command"/>
  <arg name="seed" default="0" doc="seed of the episodes"/>
  <arg name="use_sim_time" default="false" doc="publish /clock and stamp with simulated time"/>
  <arg name="status_period" default="1.0" doc="seconds between status lines"/>

  <include file="$(find cemrl_ros)/launch/sim.launch" ns="$(arg ns)">
    <arg name="config" value="$(arg config)"/>
    <arg name="mode" value="realtime"/>
    <arg name="trigger" value="$(arg trigger)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="use_sim_time" value="$(arg use_sim_time)"/>
    <arg name="status_period" value="$(arg status_period)"/>
  </include>
  <group ns="$(arg ns)">
    <node pkg="cemrl_ros" type="gait_node" name="gait" output="screen"/>
  </group>
</launch>
