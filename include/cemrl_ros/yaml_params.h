#pragma once

#include <string>

#include <ros/node_handle.h>
#include <xmlrpcpp/XmlRpcValue.h>
#include <yaml-cpp/yaml.h>

namespace cemrl_ros {

// The launch files load the same YAML config files as rosparams that the ROS-free
// tools read directly; this turns a parameter tree back into YAML for the core's
// config readers, so both front ends share one format and one validation.
YAML::Node toYaml(const XmlRpc::XmlRpcValue& value);

// The config section `key` for a node: the parameter ~key if it exists, else the
// `key` section of the file named by ~config_file, else an empty node (core defaults).
// Throws std::runtime_error for an unreadable config file.
YAML::Node configSection(const ros::NodeHandle& pnh, const std::string& key);

}  // namespace cemrl_ros
