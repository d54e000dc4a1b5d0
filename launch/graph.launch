<launch>
  <!-- The whole CEMRL loop for one robot: sim_node and robot_state_publisher (from
       sim.launch), inference_node (transition -> belief) and policy_node (transition +
       belief -> action, effort_command). Every name is relative: ns:=cheetah_1 runs it
       under a namespace, several side by side. Both nodes hot-reload the checkpoints a
       trainer announces on the latched `checkpoint` topic of that namespace. -->
  <arg name="ns" default="/" doc="namespace of this robot, e.g. cheetah_1 (/: none)"/>
  <arg name="env" default="cheetah_non_stationary_vel"
       doc="a shipped environment by name: config/ENV.yaml (README's Environments table); config:= overrides it"/>
  <arg name="config" default="$(find cemrl_ros)/config/$(arg env).yaml"
       doc="YAML config file of the sim (its env section: robot, tasks, trigger, episode length)"/>
  <arg name="robot" default="" doc="robot of robot_description (models/ROBOT.urdf), which must be the config's env.robot; empty: from the config file's name, see sim.launch"/>
  <arg name="mode" default="realtime" doc="realtime (fixed rate, latest action) or lockstep (wait for the answer to each transition)"/>
  <arg name="rate" default="" doc="control rate in Hz for realtime mode (empty: real time, 1 / the config's control step)"/>
  <arg name="action_timeout" default="0.5" doc="lockstep: seconds the sim waits for an action before applying zeros"/>
  <arg name="checkpoint" default="" doc="checkpoint file (model.ckpt) for both nodes; empty: they wait for the checkpoint topic or their load_checkpoint service"/>
  <arg name="deterministic" default="true" doc="true: the policy's mean action (deployment); false: sampled actions (data collection)"/>
  <arg name="policy_seed" default="0" doc="seed of the policy's sampling noise (deterministic:=false)"/>
  <arg name="ablation" default="checkpoint" doc="policy: what it sees of z: checkpoint (as trained), none, noise (z + N(0, z_noise_std^2)), constant (z = 0)"/>
  <arg name="z_noise_std" default="5.0" doc="policy: std of the noise ablation"/>
  <arg name="belief_timeout" default="0.1" doc="seconds the policy waits for a transition's belief before acting on the last one (keep below action_timeout)"/>
  <arg name="seed" default="0" doc="sim: seed of episode k is seed + k"/>
  <arg name="task_split" default="test" doc="sim: draw tasks from the train or test task set"/>
  <arg name="trigger" default="" doc="sim: override the config's trigger mode: none, time, location, command (empty: keep)"/>
  <arg name="episode_length" default="" doc="sim: override the config's episode length in steps (empty: keep)"/>
  <arg name="use_sim_time" default="$(eval mode == 'lockstep')" doc="set /use_sim_time: ros::Time follows the sim's /clock and the sim stamps with simulated time; default: true in lockstep, false in realtime"/>
  <arg name="publish_clock" default="$(arg use_sim_time)" doc="this robot's sim publishes /clock; with several robots under use_sim_time, false on all but one"/>
  <arg name="frame_prefix" default="" doc="prefix of this robot's tf frames, e.g. robot_1/ (robot_1/base_link under the shared world); empty: none"/>
  <arg name="state_decimation" default="1" doc="sim: publish joint_states and tf every N-th step (1: every step)"/>
  <arg name="status_period" default="1.0" doc="sim: seconds between status lines in the log (0: none)"/>
  <arg name="respawn" default="true" doc="restart sim, inference and policy when one dies (after respawn_delay; the policy acts on its last belief meanwhile and says so at ERROR, the sim applies zeros); nodelets:=true: the manager and the nodelet loaders are restarted instead. false: they stay dead, and a dead sim (or manager) ends the launch"/>
  <arg name="respawn_delay" default="1.0" doc="seconds roslaunch waits before restarting a dead node (respawn:=true)"/>
  <arg name="stale_belief_error_ticks" default="20" doc="policy: actions in a row on a stale or prior belief before its diagnostics go to ERROR (20: 1 s at 20 Hz)"/>
  <arg name="nodelets" default="false" doc="true: sim, inference and policy as nodelets in one manager (messages in memory, no TCP between them); respawn:=true then restarts the manager (all three nodelets go and come back together) and each loader, which loads its nodelet into the new manager"/>
  <arg name="output" default="screen" doc="where the nodes log: screen or log"/>

  <include file="$(find cemrl_ros)/launch/sim.launch" ns="$(arg ns)">
    <arg name="robot" value="$(arg robot)"/>
    <arg name="config" value="$(arg config)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="rate" value="$(arg rate)"/>
    <arg name="action_timeout" value="$(arg action_timeout)"/>
    <arg name="use_sim_time" value="$(arg use_sim_time)"/>
    <arg name="publish_clock" value="$(arg publish_clock)"/>
    <arg name="frame_prefix" value="$(arg frame_prefix)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="task_split" value="$(arg task_split)"/>
    <arg name="trigger" value="$(arg trigger)"/>
    <arg name="episode_length" value="$(arg episode_length)"/>
    <arg name="status_period" value="$(arg status_period)"/>
    <arg name="state_decimation" value="$(arg state_decimation)"/>
    <arg name="manager" value="$(eval 'manager' if nodelets else '')"/>
    <arg name="output" value="$(arg output)"/>
    <arg name="respawn" value="$(arg respawn)"/>
    <arg name="respawn_delay" value="$(arg respawn_delay)"/>
  </include>
  <group ns="$(arg ns)">
    <!-- Not required: without beliefs the policy still acts (on the last belief or the
         prior) and says so in its diagnostics. -->
    <group ns="inference">
      <param name="checkpoint" value="$(arg checkpoint)"/>
    </group>
    <group ns="policy">
      <param name="checkpoint" value="$(arg checkpoint)"/>
      <param name="deterministic" value="$(arg deterministic)"/>
      <param name="seed" value="$(arg policy_seed)"/>
      <param name="belief_timeout" value="$(arg belief_timeout)"/>
      <param name="stale_belief_error_ticks" value="$(arg stale_belief_error_ticks)"/>
      <param name="ablation" value="$(arg ablation)"/>
      <param name="z_noise_std" value="$(arg z_noise_std)"/>
    </group>
    <group unless="$(arg nodelets)">
      <node pkg="cemrl_ros" type="inference_node" name="inference" output="$(arg output)"
            respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)"/>
      <node pkg="cemrl_ros" type="policy_node" name="policy" output="$(arg output)"
            respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)"/>
    </group>
    <group if="$(arg nodelets)">
      <!-- A loader ends when its manager's bond breaks; respawned, it loads its nodelet
           into the manager that replaced the dead one. respawn and required exclude
           each other in roslaunch. -->
      <node pkg="nodelet" type="nodelet" name="manager" args="manager" output="$(arg output)"
            respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)"
            required="$(eval not respawn)"/>
      <node pkg="nodelet" type="nodelet" name="inference" output="$(arg output)"
            args="load cemrl_ros/InferenceNodelet manager"
            respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)"/>
      <node pkg="nodelet" type="nodelet" name="policy" output="$(arg output)"
            args="load cemrl_ros/PolicyNodelet manager"
            respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)"/>
    </group>
  </group>

  <!-- rviz:=true: see the robot run (rviz/cemrl.rviz: robot model, tf, a camera following
       base_link), in the robot's namespace, so its robot_description is the one shown. -->
  <arg name="rviz" default="false" doc="true: start rviz with rviz/cemrl.rviz (needs a display)"/>
  <node if="$(arg rviz)" ns="$(arg ns)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find cemrl_ros)/rviz/cemrl.rviz"/>
</launch>
