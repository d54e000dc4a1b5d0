<launch>
  <!-- Records a robot's transitions and beliefs into one bag file (rosbag record -O), for
       offline training with train_from_bag.launch. The topics are subscribed in `ns`
       (robot_1/transition for ns:=robot_1), but rosbag stores each name as given here,
       relative: `transition`, which is train_from_bag.launch's default bag_topic.
       rosbag writes BAG.active while it records and renames it to BAG when it is stopped
       cleanly (Ctrl-C). -->
  <arg name="bag" default="$(eval optenv('ROS_HOME', optenv('HOME', '/tmp') + '/.ros') + '/cemrl_transitions.bag')"
       doc="output bag file (overwritten if it exists); default $ROS_HOME/cemrl_transitions.bag ($ROS_HOME unset: ~/.ros)"/>
  <arg name="ns" default="/" doc="namespace of the robot whose topics are recorded, e.g. robot_1 (/: none)"/>
  <arg name="topics" default="transition belief"
       doc="space-separated topics to record, relative to ns (transition: cemrl_ros/Transition, belief: cemrl_ros/TaskBelief)"/>
  <arg name="record_args" default=""
       doc="further rosbag record options, e.g. --lz4, or --split --size=1024"/>

  <group ns="$(arg ns)">
    <node pkg="rosbag" type="record" name="record" output="screen"
          args="-O $(arg bag) $(arg record_args) $(arg topics)"/>
  </group>
</launch>
