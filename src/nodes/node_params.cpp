#include "active_pose_estimation/nodes/node_params.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include <ros/package.h>

namespace ape_nodes {
namespace {

bool typeFits(const XmlRpc::XmlRpcValue& v, const int*) {
  return v.getType() == XmlRpc::XmlRpcValue::TypeInt;
}
bool typeFits(const XmlRpc::XmlRpcValue& v, const double*) {
  return v.getType() == XmlRpc::XmlRpcValue::TypeDouble ||
         v.getType() == XmlRpc::XmlRpcValue::TypeInt;
}
bool typeFits(const XmlRpc::XmlRpcValue& v, const bool*) {
  return v.getType() == XmlRpc::XmlRpcValue::TypeBoolean;
}
bool typeFits(const XmlRpc::XmlRpcValue& v, const std::string*) {
  return v.getType() == XmlRpc::XmlRpcValue::TypeString;
}

template <typename T>
void readTyped(const ros::NodeHandle& nh, const std::string& name, const char* type, T* value) {
  if (!nh.hasParam(name)) return;
  XmlRpc::XmlRpcValue raw;
  if (!nh.getParam(name, raw) || !typeFits(raw, value) || !nh.getParam(name, *value))
    throw std::invalid_argument("~" + name + ": must be of type " + type);
}

}  // namespace

void readParam(const ros::NodeHandle& nh, const std::string& name, int* value) {
  readTyped(nh, name, "int", value);
}
void readParam(const ros::NodeHandle& nh, const std::string& name, double* value) {
  readTyped(nh, name, "double", value);
}
void readParam(const ros::NodeHandle& nh, const std::string& name, bool* value) {
  readTyped(nh, name, "bool", value);
}
void readParam(const ros::NodeHandle& nh, const std::string& name, std::string* value) {
  readTyped(nh, name, "string", value);
}

void refuseUnknownParams(const ros::NodeHandle& nh, const std::set<std::string>& known) {
  std::vector<std::string> names;
  if (!nh.getParamNames(names)) return;  // no master: nothing to check against
  const std::string prefix = nh.getNamespace() + "/";
  for (const std::string& full : names) {
    if (full.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string name =
        full.substr(prefix.size(), full.find('/', prefix.size()) - prefix.size());
    if (known.count(name)) continue;
    std::string list;
    for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
    throw std::invalid_argument("~" + name + ": unknown parameter (known: " + list + ")");
  }
}

std::string packageDirectory() {
  const std::string dir = ros::package::getPath("active_pose_estimation");
  if (dir.empty())
    throw std::runtime_error(
        "package 'active_pose_estimation' not found on ROS_PACKAGE_PATH (source devel/setup.bash)");
  return dir;
}

std::string resolveConfigPath(const std::string& param, const std::string& path,
                              const std::string& relative_default) {
  const std::string p = path.empty() ? packageDirectory() + "/" + relative_default : path;
  if (!std::ifstream(p).good())
    throw std::invalid_argument("~" + param + ": cannot open '" + p + "'");
  return p;
}

ape::sim::SensorProfile loadSensorParam(const std::string& name_or_path) {
  try {
    return ape::sim::loadSensorProfileFile(
        ape::sim::sensorProfilePath(name_or_path, packageDirectory()));
  } catch (const std::exception& e) {
    throw std::invalid_argument(std::string("~sensor: ") + e.what());
  }
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + m, v.end());
  if (v.size() % 2) return v[m];
  const double hi = v[m];
  return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + m));
}

}  // namespace ape_nodes
