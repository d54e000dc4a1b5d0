#include "cemrl_ros/string_list_param.h"

#include <sstream>
#include <stdexcept>

namespace cemrl_ros {

namespace {
std::vector<std::string> split(std::string text) {
  for (char& c : text) {
    if (c == ',') c = ' ';
  }
  std::istringstream in(text);
  std::vector<std::string> out;
  for (std::string word; in >> word;) out.push_back(word);
  return out;
}
}  // namespace

std::vector<std::string> stringList(const XmlRpc::XmlRpcValue& value, const std::string& name) {
  // XmlRpcValue's accessors are non-const; a copy is cheap for parameter-sized values.
  XmlRpc::XmlRpcValue v = value;
  if (v.getType() == XmlRpc::XmlRpcValue::TypeString) return split(static_cast<std::string>(v));
  if (v.getType() != XmlRpc::XmlRpcValue::TypeArray) {
    throw std::invalid_argument("~" + name +
                                " must be a list of strings or one string of names separated "
                                "by commas or spaces");
  }
  std::vector<std::string> out;
  for (int i = 0; i < v.size(); ++i) {
    if (v[i].getType() != XmlRpc::XmlRpcValue::TypeString ||
        static_cast<std::string>(v[i]).empty()) {
      throw std::invalid_argument("~" + name + "[" + std::to_string(i) +
                                  "] must be a non-empty string");
    }
    out.push_back(static_cast<std::string>(v[i]));
  }
  return out;
}

std::vector<std::string> stringListParam(const ros::NodeHandle& pnh, const std::string& name,
                                         const std::vector<std::string>& fallback) {
  XmlRpc::XmlRpcValue value;
  if (!pnh.getParam(name, value)) return fallback;
  return stringList(value, name);
}

}  // namespace cemrl_ros
