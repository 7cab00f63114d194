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
  while (!buffer.canTransform(target, source, stamp, &why)) {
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

void PlannerNodeOptions::loadShared(const ros::NodeHandle& nh) {
  readParam(nh, "search_config", &search_config);
  readParam(nh, "perception_config", &perception_config);
  readParam(nh, "objects", &objects_path);
  readParam(nh, "placement", &placement);
  readParam(nh, "n_sim", &n_sim);
  readParam(nh, "particles", &particles);
  readParam(nh, "seed", &seed);
  readParam(nh, "max_steps", &max_steps);
  readParam(nh, "move_service", &move_service);
  readParam(nh, "table_frame", &table_frame);
  readParam(nh, "tf_timeout_s", &tf_timeout_s);
  search_config = resolveConfigPath("search_config", search_config, "config/search.yaml");
  perception_config =
      resolveConfigPath("perception_config", perception_config, "config/perception.yaml");
  objects_path = resolveConfigPath("objects", objects_path, "config/objects.yaml");
}

void PlannerNodeOptions::applyTo(ape::pomcp::PlannerOptions* planner, int* max_steps) const {
  planner->num_simulations = n_sim;
  planner->num_particles = particles;
  planner->seed = static_cast<uint64_t>(seed);
  if (this->max_steps > 0) *max_steps = this->max_steps;
}

void PlannerNodeOptions::validateShared() const {
  auto fail = [](const std::string& name, const std::string& why) {
    throw std::invalid_argument("~" + name + ": " + why);
  };
  if (placement != "flat" && placement != "upright" && placement != "any")
    fail("placement", "'" + placement + "' is not flat, upright or any");
  if (n_sim < 1) fail("n_sim", "must be >= 1");
  if (particles < 1) fail("particles", "must be >= 1");
  if (seed < 0) fail("seed", "must be >= 0");
  if (max_steps < 0) fail("max_steps", "must be >= 0 (0: the options' own budget)");
  if (move_service.empty()) fail("move_service", "must not be empty");
  if (table_frame.empty()) fail("table_frame", "must not be empty");
  if (!(tf_timeout_s > 0.0) || !std::isfinite(tf_timeout_s)) fail("tf_timeout_s", "must be > 0");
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
