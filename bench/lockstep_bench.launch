<launch>
  <!-- roslaunch cemrl_ros lockstep_bench.launch   (or: scripts/cemrl.sh bench) -->
  <arg name="count" default="5000" doc="transitions to time after the warm-up"/>
  <node pkg="cemrl_ros" type="sim_node" name="sim" output="log">
    <rosparam command="load" file="$(find cemrl_ros)/config/cheetah_non_stationary_vel.yaml"/>
    <param name="mode" value="lockstep"/>
    <param name="status_period" value="0"/>
  </node>
  <node pkg="cemrl_ros" type="lockstep_bench_node" name="lockstep_bench" output="screen"
        required="true">
    <param name="count" value="$(arg count)"/>
  </node>
</launch>
