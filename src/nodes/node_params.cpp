#include "active_pose_estimation/nodes/node_params.h"

#include "active_pose_estimation/nodes/belief_conversions.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include <ros/package.h>
#include <tf2_eigen/tf2_eigen.h>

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

bool waitForPose(const tf2_ros::Buffer& buffer, const std::string& target,
                 const std::string& source, const ros::Time& stamp, double timeout_s,
                 Eigen::Isometry3d* pose, std::string* error) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout_s);
  std::string why;
  // canTransform appends its reason to `why` on every call: keep only the last one.
  while (why.clear(), !buffer.canTransform(target, source, stamp, &why)) {
    if (ros::WallTime::now() >= end || !ros::ok()) {

      if (error) *error = why;
      return false;
    }
    ros::WallDuration(0.0005).sleep();
  }
  try {
    *pose = tf2::transformToEigen(buffer.lookupTransform(target, source, stamp));
  } catch (const tf2::TransformException& e) {
    if (error) *error = e.what();
    return false;
  }
  return true;
}

bool cameraViewAt(const tf2_ros::Buffer& buffer, const std::string& table_frame,
                  const std_msgs::Header& header, double timeout_s, const ape::GridSpec& grid,
                  const char* who, Eigen::Isometry3d* pose, ape::Cell2* cell) {
  std::string error;
  if (!waitForPose(buffer, table_frame, header.frame_id, header.stamp, timeout_s, pose, &error)) {
    ROS_WARN_THROTTLE(5.0, "%s: no TF %s -> '%s' at the message's stamp, skipped: %s", who,
                      table_frame.c_str(), header.frame_id.c_str(), error.c_str());
    return false;
  }
  if (!cameraCell(grid, *pose, cell)) {
    ROS_WARN_THROTTLE(5.0, "%s: the camera is not over the grid, skipped", who);
    return false;
  }
  return true;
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
