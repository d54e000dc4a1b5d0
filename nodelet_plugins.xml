<library path="lib/libcemrl_nodelets">
  <class name="cemrl_ros/SimNodelet" type="cemrl_ros::SimNodelet" base_class_type="nodelet::Nodelet">
    <description>sim_node as a nodelet: one MuJoCo robot, lockstep or real time</description>
  </class>
  <class name="cemrl_ros/InferenceNodelet" type="cemrl_ros::InferenceNodelet" base_class_type="nodelet::Nodelet">
    <description>inference_node as a nodelet: the GMM belief of the last T transitions</description>
  </class>
  <class name="cemrl_ros/PolicyNodelet" type="cemrl_ros::PolicyNodelet" base_class_type="nodelet::Nodelet">
    <description>policy_node as a nodelet: state and belief in, action out</description>
  </class>
</library>
