// Typed reading of private parameters for the nodes (sim_node, search_node,
// pose_estimation_node): a parameter that is set with the wrong type is an error, never
// silently replaced by the default or rounded. And what the estimator nodes share.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <ros/node_handle.h>
#include <std_msgs/Header.h>
#include <tf2_ros/buffer.h>

#include "active_pose_estimation/core/grid.h"
#include "active_pose_estimation/pomcp/planner.h"

namespace ape_nodes {

/// Reads private parameter `name` into *value if it is set. Throws std::invalid_argument
/// "~name: must be of type T" when it is set with another type (an int parameter only from
/// an XmlRpc integer, a double from a double or an integer, a bool from a bool).
void readParam(const ros::NodeHandle& nh, const std::string& name, int* value);
void readParam(const ros::NodeHandle& nh, const std::string& name, double* value);
void readParam(const ros::NodeHandle& nh, const std::string& name, bool* value);
void readParam(const ros::NodeHandle& nh, const std::string& name, std::string* value);

/// The package's source/share directory; throws std::runtime_error when it is not on
/// ROS_PACKAGE_PATH.
std::string packageDirectory();

/// `path` if not empty, else <package>/<relative_default>; then checks the file can be
/// opened. Throws std::invalid_argument "~param: cannot open 'path'".
std::string resolveConfigPath(const std::string& param, const std::string& path,
                              const std::string& relative_default);

/// The parameters both estimator nodes share (search_node, pose_estimation_node).
struct PlannerNodeOptions {
  std::string search_config;      ///< empty: <package>/config/search.yaml
  std::string perception_config;  ///< empty: <package>/config/perception.yaml
  std::string objects_path;       ///< ~objects; empty: <package>/config/objects.yaml
  std::string placement = "any";  ///< pose hypotheses of the belief: flat | upright | any
  int n_sim = 200;                ///< N_sim
  int particles = 200;            ///< K
  int seed = 1;                   ///< planner seed, >= 0
  int max_steps = 0;              ///< real-step budget; 0: the options' own
  std::string move_service = "sim/move";
  std::string table_frame = "table";
  double tf_timeout_s = 0.5;

  /// Reads the shared private parameters over the defaults and resolves the package paths.
  void loadShared(const ros::NodeHandle& private_nh);
  /// Throws std::invalid_argument "~name: why".
  void validateShared() const;
  /// Puts ~n_sim, ~particles and ~seed into `planner`, and ~max_steps into *max_steps when
  /// it is set (> 0).
  void applyTo(ape::pomcp::PlannerOptions* planner, int* max_steps) const;
};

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
