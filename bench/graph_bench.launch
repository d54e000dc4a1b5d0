<launch>
  <!-- roslaunch bench/graph_bench.launch checkpoint:=/abs/path/model.ckpt -->
  <arg name="checkpoint" doc="model.ckpt for the inference and policy nodes and the in-process loop"/>
  <arg name="config" default="$(find cemrl_ros)/config/cheetah_non_stationary_vel.yaml" doc="sim config"/>
  <arg name="state_decimation" default="1" doc="sim: joint_states and tf every N-th step (robot_state_publisher runs on each)"/>
  <arg name="nodelets" default="false" doc="true: sim, inference and policy as nodelets in one manager"/>
  <arg name="count" default="5000" doc="ticks to time after the warm-up"/>
  <include file="$(find cemrl_ros)/launch/graph.launch">
    <arg name="mode" value="lockstep"/>
    <arg name="checkpoint" value="$(arg checkpoint)"/>
    <arg name="config" value="$(arg config)"/>
    <arg name="status_period" value="0"/>
    <arg name="nodelets" value="$(arg nodelets)"/>
    <arg name="state_decimation" value="$(arg state_decimation)"/>
    <arg name="output" value="log"/>
  </include>
  <node pkg="cemrl_ros" type="graph_bench_node" name="graph_bench" output="screen" required="true">
    <param name="count" value="$(arg count)"/>
    <param name="checkpoint" value="$(arg checkpoint)"/>
  </node>
</launch>
