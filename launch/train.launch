<launch>
  <!-- Live training for one robot: sim_node in lockstep (as fast as the graph answers),
       a controller that answers every transition, and trainer_node learning from the
       robot's `transition` topic. Everything runs under `ns`; the trainer announces its
       checkpoints on the latched `ns/checkpoint` topic and writes them to out_dir.
       For several robots and one trainer, run the robots with sim.launch under their
       own namespaces and one trainer_node with ~transition_topics listing them all
       (test/ros/trainer_live.test does that). -->
  <arg name="env" default="cheetah_non_stationary_vel"
       doc="a shipped environment by name: config/ENV.yaml (README's Environments table); config:= overrides it"/>
  <arg name="config" default="$(find cemrl_ros)/config/$(arg env).yaml"
       doc="YAML config for the sim (env section) and the trainer (all sections)"/>
  <arg name="robot" default="" doc="robot of robot_description (models/ROBOT.urdf), which must be the config's env.robot; empty: from the config file's name, see sim.launch"/>
  <arg name="out_dir" default=""
       doc="trainer output directory (model.ckpt, checkpoint.ckpt, progress.csv); empty: the node's default $ROS_HOME/cemrl_trainer ($ROS_HOME unset: ~/.ros)"/>
  <arg name="ns" default="/" doc="namespace of the robot and its trainer, e.g. robot_1 (/: none)"/>
  <arg name="controller" default="gait"
       doc="what answers the transitions: gait (open-loop gait_node, until a policy is trained) or policy (inference_node + policy_node sampling actions, hot-reloading the trainer's checkpoints)"/>
  <arg name="resume" default="false" doc="continue from out_dir's checkpoint (it holds the replay buffer)"/>
  <arg name="seed" default="0" doc="sim: seed of episode k is seed + k"/>
  <arg name="task_split" default="train" doc="sim: draw tasks from the train or test task set"/>
  <arg name="trigger" default="" doc="sim: override the config's trigger mode: none, time, location, command (empty: keep)"/>
  <arg name="action_timeout" default="0.5" doc="sim: seconds to wait for an action before applying zeros"/>
  <arg name="transitions_per_update" default="4000" doc="trainer: new transitions between two updates"/>
  <arg name="min_transitions" default="1000" doc="trainer: transitions in the buffer before the first update"/>
  <arg name="max_updates" default="0" doc="trainer: stop updating after this many (0: no limit)"/>
  <arg name="state_decimation" default="20" doc="sim: joint_states and tf every N-th step (lockstep runs thousands of steps/s; robot_state_publisher asks the master for tf_prefix on every joint state)"/>
  <arg name="status_period" default="1.0" doc="sim: seconds between status lines in the log (0: none)"/>
  <arg name="output" default="screen" doc="where the nodes log: screen or log"/>
  <arg name="use_sim_time" default="true" doc="set /use_sim_time: ros::Time follows the sim's /clock and everything is stamped with simulated time (lockstep runs far ahead of the wall clock; false: wall clock at start + simulated time)"/>
  <arg name="publish_clock" default="$(arg use_sim_time)" doc="this robot's sim publishes /clock; with several robots under use_sim_time, false on all but one"/>
  <arg name="frame_prefix" default="" doc="prefix of this robot's tf frames, e.g. robot_1/ (robot_1/base_link under the shared world); empty: none"/>

  <!-- Any other controller stops roslaunch at once ("Unable to load file ...:
       controller_must_be_gait_or_policy") instead of leaving the sim unanswered. -->
  <param if="$(eval controller not in ('gait', 'policy'))" name="controller_error"
         value="$(find controller_must_be_gait_or_policy)"/>

  <include file="$(find cemrl_ros)/launch/sim.launch" ns="$(arg ns)">
    <arg name="robot" value="$(arg robot)"/>
    <arg name="config" value="$(arg config)"/>
    <arg name="mode" value="lockstep"/>
    <arg name="use_sim_time" value="$(arg use_sim_time)"/>
    <arg name="publish_clock" value="$(arg publish_clock)"/>
    <arg name="frame_prefix" value="$(arg frame_prefix)"/>
    <arg name="action_timeout" value="$(arg action_timeout)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="task_split" value="$(arg task_split)"/>
    <arg name="trigger" value="$(arg trigger)"/>
    <arg name="status_period" value="$(arg status_period)"/>
    <arg name="state_decimation" value="$(arg state_decimation)"/>
    <arg name="output" value="$(arg output)"/>
  </include>

  <group ns="$(arg ns)">
    <node if="$(eval controller == 'gait')" pkg="cemrl_ros" type="gait_node" name="gait"
          output="$(arg output)" required="true"/>
    <!-- Sampled actions (deterministic false) for exploration, from the trainer's
         untrained model at first (~initial_checkpoint), then from each update. -->
    <group if="$(eval controller == 'policy')">
      <node pkg="cemrl_ros" type="inference_node" name="inference" output="$(arg output)"
            required="true"/>
      <node pkg="cemrl_ros" type="policy_node" name="policy" output="$(arg output)"
            required="true">
        <param name="deterministic" value="false"/>
        <param name="seed" value="$(arg seed)"/>
      </node>
    </group>

    <node pkg="cemrl_ros" type="trainer_node" name="trainer" output="$(arg output)"
          required="true">
      <param name="config_file" value="$(arg config)"/>
      <param if="$(eval out_dir != '')" name="out_dir" value="$(arg out_dir)"/>
      <param name="resume" value="$(arg resume)"/>
      <rosparam param="transition_topics">[transition]</rosparam>
      <param name="transitions_per_update" value="$(arg transitions_per_update)"/>
      <param name="min_transitions" value="$(arg min_transitions)"/>
      <param name="max_updates" value="$(arg max_updates)"/>
      <!-- The sampling policy needs a model before the first update: the untrained one. -->
      <param name="initial_checkpoint" value="$(eval controller == 'policy')"/>
    </node>
  </group>
</launch>
