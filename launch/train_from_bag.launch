<launch>
  <!-- Offline training as a batch job: trainer_node on bag files (record.launch or a
       plain `rosbag record /transition` writes them), no live topics. The bags are read
       once at start into the replay buffer; bags that cannot be read, or lack the topic,
       are reported in the log and skipped. Then `epochs` epochs of the config's update
       (ELBO steps, then SAC updates) on the buffer, a progress line with an ETA after
       each; the final checkpoint goes to out_dir/model.ckpt, is announced on the latched
       `ns/checkpoint` topic and the trainer exits (status 0; 1 when no bag gave a
       transition or an update failed), which ends this launch (required). epochs:=0
       keeps the trainer serving instead: one update per transitions_per_update, until
       stopped. -->
  <arg name="bags" default=""
       doc="bag files, separated by spaces or commas (e.g. &quot;a.bag,b.bag&quot;)"/>
  <arg name="bag_topic" default="transition"
       doc="topic of the cemrl_ros/Transition messages exactly as stored in the bags (rosbag info shows it): record.launch stores transition, rosbag record -a or an absolute name stores /transition, /robot_1/transition"/>
  <arg name="config" default="$(find cemrl_ros)/config/cheetah_non_stationary_vel.yaml"
       doc="YAML config of the trainer (the bags must come from its env's robot)"/>
  <arg name="out_dir" default=""
       doc="trainer output directory (model.ckpt, checkpoint.ckpt, progress.csv); empty: the node's default $ROS_HOME/cemrl_trainer ($ROS_HOME unset: ~/.ros)"/>
  <arg name="ns" default="/" doc="namespace of the trainer (its checkpoint topic and services)"/>
  <arg name="resume" default="false" doc="continue from out_dir's checkpoint (it holds the replay buffer)"/>
  <arg name="transitions_per_update" default="4000" doc="epochs:=0 only: new transitions between two updates"/>
  <arg name="min_transitions" default="1000" doc="epochs:=0 only: transitions in the buffer before the first update"/>
  <arg name="epochs" default="10" doc="epochs over the bags' data, then write the final checkpoint and exit; 0: serve (updates by transitions_per_update, min_transitions and max_updates) until stopped"/>
  <arg name="max_updates" default="0" doc="epochs:=0 only: stop updating after this many (0: no limit)"/>
  <arg name="output" default="screen" doc="where the node logs: screen or log"/>

  <group ns="$(arg ns)">
    <node pkg="cemrl_ros" type="trainer_node" name="trainer" output="$(arg output)"
          required="true">
      <param name="config_file" value="$(arg config)"/>
      <param if="$(eval out_dir != '')" name="out_dir" value="$(arg out_dir)"/>
      <param name="resume" value="$(arg resume)"/>
      <!-- ~bags is a list: the arg is split on commas and spaces into a YAML list. -->
      <rosparam param="bags" subst_value="true">$(eval str(str(arg('bags')).replace(',', ' ').split()))</rosparam>
      <param name="bag_topic" value="$(arg bag_topic)"/>
      <rosparam param="transition_topics">[]</rosparam>
      <param name="transitions_per_update" value="$(arg transitions_per_update)"/>
      <param name="min_transitions" value="$(arg min_transitions)"/>
      <param name="max_updates" value="$(arg max_updates)"/>
      <param name="epochs" value="$(arg epochs)"/>
    </node>
  </group>
</launch>
