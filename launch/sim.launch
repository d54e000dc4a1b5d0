<launch>
  <!-- One simulated robot: sim_node + robot_state_publisher. Names are relative:
       include it with ns="robot_1" to run several robots side by side. -->
  <arg name="env" default="cheetah_non_stationary_vel"
       doc="a shipped environment by name: config/ENV.yaml (README's Environments table); config:= overrides it"/>
  <arg name="config" default="$(find cemrl_ros)/config/$(arg env).yaml"
       doc="YAML config file (its env section sets robot, tasks, trigger, episode length)"/>
  <arg name="robot" default=""
       doc="robot whose models/ROBOT.urdf is robot_description; it must be the config's env.robot, or the sim stops with an error saying so. Empty: from the config file's name, or its directory's for a config.yaml (weights/NAME/, a run's output): ant*, walker2d*, hopper* name those robots, any other the half_cheetah"/>
  <!-- The config's robot cannot be read from the YAML here, so its file name stands in;
       the sim checks the pick against env.robot. -->
  <arg name="urdf_robot" value="$(eval robot if robot else (lambda n: ([r for r in ['ant', 'walker2d', 'hopper'] if n.startswith(r)] + ['half_cheetah'])[0])(config.split('/')[-2:][0] if config.split('/')[-1] == 'config.yaml' else config.split('/')[-1]))"/>
  <arg name="mode" default="realtime" doc="realtime (fixed rate, latest action) or lockstep (wait for the answer to each transition)"/>
  <arg name="rate" default="" doc="control rate in Hz for realtime mode (empty: real time, 1 / the config's control step: 20 Hz for the cheetah and ant, 125 Hz for walker2d and hopper)"/>
  <arg name="action_timeout" default="0.5" doc="lockstep: seconds to wait for an action before applying zeros"/>
  <arg name="use_sim_time" default="$(eval mode == 'lockstep')" doc="set /use_sim_time: every node's ros::Time follows /clock, and the sim stamps with its simulated time (s since it started). Default: true in lockstep (simulated time runs ahead of the wall clock there), false in realtime"/>
  <arg name="publish_clock" default="$(arg use_sim_time)" doc="this sim publishes /clock (its simulated time). Only one sim may: with several robots under use_sim_time set it false on all but one; theirs then stamp with their own simulated time, which in lockstep drifts from /clock (a sim that finds /clock already published publishes none and says so)"/>
  <arg name="frame_prefix" default="" doc="prefix of this robot's tf frames, e.g. robot_1/: robot_1/base_link, robot_1/bthigh, ... under the shared world frame (sim's tf and joint_states frame_id, robot_state_publisher's tf_prefix); empty: base_link, ..."/>
  <arg name="seed" default="0" doc="seed of episode k is seed + k (reset noise, triggers, task draws)"/>
  <arg name="task_split" default="test" doc="draw tasks from the train or test task set"/>
  <arg name="trigger" default="" doc="override the config's trigger mode: none, time, location, command (empty: keep)"/>
  <arg name="episode_length" default="" doc="override the config's episode length in control steps (empty: keep)"/>
  <arg name="state_decimation" default="1" doc="publish joint_states and tf every N-th step (1: every step; lockstep training at thousands of steps/s rarely needs them all)"/>
  <arg name="status_period" default="1.0" doc="seconds between status lines in the log (0: none)"/>
  <arg name="manager" default="" doc="nodelet manager to load the sim into (cemrl_ros/SimNodelet); empty: its own process, sim_node"/>
  <arg name="output" default="screen" doc="where the nodes log: screen or log"/>
  <arg name="respawn" default="false" doc="restart the sim when it dies (a new episode starts); false: the sim is required, and its death ends the launch"/>
  <arg name="respawn_delay" default="1.0" doc="seconds roslaunch waits before restarting a dead sim (respawn:=true)"/>

  <param name="/use_sim_time" value="$(arg use_sim_time)"/>
  <group>
    <param name="robot_description" textfile="$(find cemrl_ros)/models/$(arg urdf_robot).urdf"/>
    <!-- The sim's private parameters, set here once for either way of running it. -->
    <group ns="sim">
      <rosparam command="load" file="$(arg config)"/>
      <param if="$(eval trigger != '')" name="env/trigger/mode" value="$(arg trigger)"/>
      <param if="$(eval episode_length != '')" name="env/episode_length" type="int" value="$(arg episode_length)"/>
      <param name="mode" value="$(arg mode)"/>
      <param if="$(eval rate != '')" name="rate" value="$(arg rate)"/>
      <param name="action_timeout" value="$(arg action_timeout)"/>
      <param name="seed" value="$(arg seed)"/>
      <param name="task_split" value="$(arg task_split)"/>
      <param name="status_period" value="$(arg status_period)"/>
      <param name="state_decimation" value="$(arg state_decimation)"/>
      <param name="publish_clock" value="$(arg publish_clock)"/>
      <param name="frame_prefix" value="$(arg frame_prefix)"/>
    </group>
    <!-- respawn and required exclude each other in roslaunch. -->
    <node unless="$(eval manager != '')" pkg="cemrl_ros" type="sim_node" name="sim"
          output="$(arg output)" respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)"
          required="$(eval not respawn)"/>
    <!-- The loader re-loads the nodelet into a respawned manager. -->
    <node if="$(eval manager != '')" pkg="nodelet" type="nodelet" name="sim"
          args="load cemrl_ros/SimNodelet $(arg manager)" output="$(arg output)"
          respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)"
          required="$(eval not respawn)"/>
    <!-- Debian 12's robot_state_publisher (1.15.2) has tf_prefix (searched from its
         private namespace up), not ROS 2's frame_prefix: "robot_1" gives robot_1/bthigh. -->
    <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher">
      <param name="tf_prefix" value="$(eval frame_prefix.strip('/'))"/>
      <!-- Every joint state becomes tf (state_decimation sets their rate): its default
           skips states less than 1 / publish_frequency (50 Hz) apart in stamp time, which
           would leave the 125 Hz robots' tf without most of the transitions' stamps. -->
      <param name="ignore_timestamp" value="true"/>
    </node>
  </group>
</launch>
