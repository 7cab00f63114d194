// Typed reading of private parameters for the nodes (sim_node, search_node,
// pose_estimation_node): a parameter that is set with the wrong type is an error, never
// silently replaced by the default or rounded. And what the estimator nodes share.
#pragma once

#include <optional>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <ros/node_handle.h>
#include <std_msgs/Header.h>
#include <tf2_ros/buffer.h>

#include "active_pose_estimation/core/grid.h"

namespace ape_nodes {

/// Reads private parameter `name` into *value if it is set. Throws std::invalid_argument
/// "~name: must be of type T" when it is set with another type (an int parameter only from
/// an XmlRpc integer, a double from a double or an integer, a bool from a bool).
void readParam(const ros::NodeHandle& nh, const std::string& name, int* value);
void readParam(const ros::NodeHandle& nh, const std::string& name, double* value);
void readParam(const ros::NodeHandle& nh, const std::string& name, bool* value);
void readParam(const ros::NodeHandle& nh, const std::string& name, std::string* value);
/// The same into an optional: left empty when the parameter is not set.
template <class T>
void readOptionalParam(const ros::NodeHandle& nh, const std::string& name,
                       std::optional<T>* value) {
  if (!nh.hasParam(name)) return;
  T v{};
  readParam(nh, name, &v);
  *value = v;
}

/// Throws std::invalid_argument "~name: unknown parameter (known: ...)" for a parameter in
/// the node's private namespace that is not in `known` (e.g. a misspelt `_nsim:=5`, which
/// would otherwise be silently ignored).
void refuseUnknownParams(const ros::NodeHandle& private_nh, const std::set<std::string>& known);

/// The package's source/share directory; throws std::runtime_error when it is not on
/// ROS_PACKAGE_PATH.
std::string packageDirectory();

/// `path` if not empty, else <package>/<relative_default>; then checks the file can be
/// opened. Throws std::invalid_argument "~param: cannot open 'path'".
std::string resolveConfigPath(const std::string& param, const std::string& path,
                              const std::string& relative_default);

/// `source` in `target` at `stamp` (e.g. the camera pose in the table frame at an image's
/// stamp), polling the buffer every 0.5 ms up to `timeout_s` (tf2's own wait polls coarser,
/// which would add ~5 ms to every step). False, with the reason in *error, when it does not
/// arrive in time.
bool waitForPose(const tf2_ros::Buffer& buffer, const std::string& target,
                 const std::string& source, const ros::Time& stamp, double timeout_s,
                 Eigen::Isometry3d* pose, std::string* error);

/// Where the camera was for a message from it: its pose in `table_frame` at the header's
/// stamp and the grid cell under it. False, after a throttled warning naming `who`, when TF
/// does not arrive within `timeout_s` or the camera is not over the grid.
bool cameraViewAt(const tf2_ros::Buffer& buffer, const std::string& table_frame,
                  const std_msgs::Header& header, double timeout_s, const ape::GridSpec& grid,
                  const char* who, Eigen::Isometry3d* pose, ape::Cell2* cell);

/// The median of `values` (0 when empty).
double median(std::vector<double> values);

}  // namespace ape_nodes
