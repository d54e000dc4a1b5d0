#include "cemrl_ros/yaml_params.h"

#include "cemrl/io/config_reader.h"

namespace cemrl_ros {

YAML::Node toYaml(const XmlRpc::XmlRpcValue& value) {
  // XmlRpcValue's accessors are non-const.
  auto& v = const_cast<XmlRpc::XmlRpcValue&>(value);
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean: return YAML::Node(static_cast<bool>(v));
    case XmlRpc::XmlRpcValue::TypeInt: return YAML::Node(static_cast<int>(v));
    case XmlRpc::XmlRpcValue::TypeDouble: return YAML::Node(static_cast<double>(v));
    case XmlRpc::XmlRpcValue::TypeString: return YAML::Node(static_cast<std::string>(v));
    case XmlRpc::XmlRpcValue::TypeArray: {
      YAML::Node out(YAML::NodeType::Sequence);
      // Indexed: XmlRpcValue's begin()/end() walk a struct's members, not an array.
      // NOLINTNEXTLINE(modernize-loop-convert)
      for (int i = 0; i < v.size(); ++i) out.push_back(toYaml(v[i]));
      return out;
    }
    case XmlRpc::XmlRpcValue::TypeStruct: {
      YAML::Node out(YAML::NodeType::Map);
      for (auto& item : v) out[item.first] = toYaml(item.second);
      return out;
    }
    default: return YAML::Node();
  }
}

YAML::Node configSection(const ros::NodeHandle& pnh, const std::string& key) {
  XmlRpc::XmlRpcValue value;
  if (pnh.getParam(key, value)) return toYaml(value);
  std::string file;
  if (pnh.getParam("config_file", file) && !file.empty()) {
    return cemrl::loadYamlFile(file)[key];
  }
  return YAML::Node();
}

}  // namespace cemrl_ros
