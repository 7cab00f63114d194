// Typed reading of private parameters for the nodes (sim_node, search_node,
// pose_estimation_node): a parameter that is set with the wrong type is an error, never
// silently replaced by the default or rounded; the package's files; the median the estimators'
// diagnostics report.
#pragma once

#include <optional>
#include <set>
#include <string>
#include <vector>

#include <ros/node_handle.h>

#include "active_pose_estimation/sim/sensor_profile.h"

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

/// The sensor profile that ~sensor names (a name of <package>/config/sensors/ or a file).
/// Throws std::invalid_argument "~sensor: ..." saying what it tried or what is wrong in it.
ape::sim::SensorProfile loadSensorParam(const std::string& name_or_path);

/// The median of `values` (0 when empty).
double median(std::vector<double> values);

}  // namespace ape_nodes
