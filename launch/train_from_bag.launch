<launch>
  <!-- Offline training: trainer_node on bag files (record.launch writes them), no live
       topics. The bags are read once at start into the replay buffer; bags that cannot
       be read, or lack the topic, are reported in the log and skipped. Checkpoints go to
       out_dir and are announced on the latched `ns/checkpoint` topic. -->
  <arg name="bags" default=""
       doc="bag files, separated by spaces or commas (e.g. &quot;a.bag,b.bag&quot;)"/>
  <arg name="bag_topic" default="transition"
       doc="topic of the cemrl_ros/Transition messages exactly as stored in the bags (rosbag info shows it): record.launch stores transition, rosbag record -a or an absolute name stores /transition, /robot_1/transition"/>
  <arg name="config" default="$(find cemrl_ros)/config/cheetah_non_stationary_vel.yaml"
       doc="YAML config of the trainer (the bags must come from its env's robot)"/>
  <arg name="out_dir" default=""
       doc="trainer output directory (model.ckpt, checkpoint.ckpt, progress.csv); empty: the node's default ~/.ros/cemrl_trainer"/>
  <arg name="ns" default="/" doc="namespace of the trainer (its checkpoint topic and services)"/>
  <arg name="resume" default="false" doc="continue from out_dir's checkpoint (it holds the replay buffer)"/>
  <arg name="transitions_per_update" default="4000" doc="new transitions between two updates"/>
  <arg name="min_transitions" default="1000" doc="transitions in the buffer before the first update"/>
  <arg name="max_updates" default="0" doc="stop updating after this many (0: no limit)"/>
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
    </node>
  </group>
</launch>
