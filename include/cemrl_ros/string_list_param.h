#pragma once

#include <string>
#include <vector>

#include <ros/node_handle.h>
#include <xmlrpcpp/XmlRpcValue.h>

namespace cemrl_ros {

// A list-of-names parameter (topics, bag files) in any form a user can give it: a YAML
// list from a launch file's <rosparam>, or one string from <param value=...> or
// `rosrun ... _name:=a.bag,b.bag`, split on commas and white space. NodeHandle::param
// would silently fall back to the default for the string form.
// Throws std::invalid_argument naming the parameter for any other type, or a list
// entry that is not a non-empty string.
std::vector<std::string> stringList(const XmlRpc::XmlRpcValue& value, const std::string& name);

// ~name through stringList(); `fallback` when the parameter is not set.
std::vector<std::string> stringListParam(const ros::NodeHandle& pnh, const std::string& name,
                                         const std::vector<std::string>& fallback);

}  // namespace cemrl_ros
