<launch>
  <!-- The main job: the non-stationary half-cheetah in real time, headless, driven by the
       shipped CEMRL model (weights/cheetah_non_stationary_vel). The goal velocity changes
       under the robot and nobody tells it: inference_node infers the task from the last
       transitions and policy_node acts on it. The sim's status lines print goal
       velocity, actual velocity and reward; `rostopic echo /belief` shows the belief.
       controller:=gait drives it open-loop instead (no adaptation), for comparison. -->
  <arg name="ns" default="/" doc="namespace of this robot, e.g. cheetah_1 (/: none)"/>
  <arg name="config" default="$(find cemrl_ros)/config/cheetah_non_stationary_vel.yaml"
       doc="YAML config file; its env section must match the checkpoint's"/>
  <arg name="checkpoint" default="$(find cemrl_ros)/weights/cheetah_non_stationary_vel/model.ckpt"
       doc="trained model for inference and policy (model.ckpt of cemrl_train or trainer_node)"/>
  <arg name="controller" default="policy" doc="policy (CEMRL: inference + policy) or gait (open-loop gait_node)"/>
  <arg name="trigger" default="time" doc="when the task changes: time (every 100-300 steps, visible at once), location (landmarks every 10-15 m, as in training), none, command (only ~set_task)"/>
  <arg name="seed" default="0" doc="seed of the episodes"/>
  <arg name="mode" default="realtime" doc="realtime (20 Hz, as a robot) or lockstep (as fast as the graph answers)"/>
  <arg name="use_sim_time" default="$(eval mode == 'lockstep')" doc="set /use_sim_time: ros::Time follows the sim's /clock and the sim stamps with simulated time; default: true in lockstep, false in realtime"/>
  <arg name="publish_clock" default="$(arg use_sim_time)" doc="this robot's sim publishes /clock; with several robots under use_sim_time, false on all but one"/>
  <arg name="frame_prefix" default="" doc="prefix of this robot's tf frames, e.g. robot_1/ (robot_1/base_link under the shared world); empty: none"/>
  <arg name="status_period" default="1.0" doc="seconds between status lines"/>
  <arg name="respawn" default="true" doc="restart a node that dies (sim, inference, policy, gait) after respawn_delay; false: a dead node stays dead (a dead sim ends the launch)"/>
  <arg name="respawn_delay" default="1.0" doc="seconds before a dead node is restarted"/>

  <param if="$(eval controller not in ('gait', 'policy'))" name="controller_error"
         value="$(find controller_must_be_gait_or_policy)"/>

  <include if="$(eval controller == 'policy')" file="$(find cemrl_ros)/launch/graph.launch">
    <arg name="ns" value="$(arg ns)"/>
    <arg name="config" value="$(arg config)"/>
    <arg name="checkpoint" value="$(arg checkpoint)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="trigger" value="$(arg trigger)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="use_sim_time" value="$(arg use_sim_time)"/>
    <arg name="publish_clock" value="$(arg publish_clock)"/>
    <arg name="frame_prefix" value="$(arg frame_prefix)"/>
    <arg name="status_period" value="$(arg status_period)"/>
    <arg name="respawn" value="$(arg respawn)"/>
    <arg name="respawn_delay" value="$(arg respawn_delay)"/>
  </include>

  <group if="$(eval controller == 'gait')">
    <include file="$(find cemrl_ros)/launch/sim.launch" ns="$(arg ns)">
      <arg name="config" value="$(arg config)"/>
      <arg name="mode" value="$(arg mode)"/>
      <arg name="trigger" value="$(arg trigger)"/>
      <arg name="seed" value="$(arg seed)"/>
      <arg name="use_sim_time" value="$(arg use_sim_time)"/>
      <arg name="publish_clock" value="$(arg publish_clock)"/>
      <arg name="frame_prefix" value="$(arg frame_prefix)"/>
      <arg name="status_period" value="$(arg status_period)"/>
      <arg name="respawn" value="$(arg respawn)"/>
      <arg name="respawn_delay" value="$(arg respawn_delay)"/>
    </include>
    <group ns="$(arg ns)">
      <node pkg="cemrl_ros" type="gait_node" name="gait" output="screen"
            respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)"/>
    </group>
  </group>

  <!-- rviz:=true: see the robot run (rviz/cemrl.rviz: robot model, tf, a camera following
       base_link). Started here rather than through graph.launch so controller:=gait gets
       it too; in the robot's namespace, so its robot_description is the one shown. -->
  <arg name="rviz" default="false" doc="true: start rviz with rviz/cemrl.rviz (needs a display)"/>
  <node if="$(arg rviz)" ns="$(arg ns)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find cemrl_ros)/rviz/cemrl.rviz"/>
</launch>
