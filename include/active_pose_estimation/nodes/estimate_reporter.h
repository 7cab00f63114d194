// estimate_report: a headless observer of the pipeline for scripts/ros_demo.sh. Prints the
// estimators' status lines as they arrive (search_node/status, pose_estimation_node/status),
// then, once pose/estimate, pose/estimate_cells and sim/ground_truth are all in, the estimate
// next to the ground truth, and shuts down with exit code 0 (cells equal, pose within
// tolerance), 1 (wrong estimate) or 2 (timeout).
//
// Parameters (private): ~objects (<pkg>/config/objects.yaml), ~cell_size_m (0.02),
//   ~timeout_s (180), ~translation_tolerance_m (0.005), ~rotation_tolerance_rad (0.05).
#pragma once

#include <string>

#include <geometry_msgs/PoseStamped.h>
#include <ros/ros.h>
#include <std_msgs/String.h>

#include "active_pose_estimation/GroundTruth.h"
#include "active_pose_estimation/core/object_library.h"

namespace ape_nodes {

class EstimateReporter {
 public:
  /// Throws std::invalid_argument for a bad parameter.
  EstimateReporter(ros::NodeHandle nh, ros::NodeHandle private_nh);
  /// 0 success, 1 wrong estimate, 2 timeout, -1 still running.
  int exitCode() const { return exit_code_; }

 private:
  void onStatus(const std::string& who, const std_msgs::String::ConstPtr& msg);
  void tryReport();
  void onTimeout(const ros::WallTimerEvent&);

  ape::ObjectLibrary library_;
  double cell_size_m_ = 0.02;
  double timeout_s_ = 180.0;
  double translation_tolerance_m_ = 0.005;
  double rotation_tolerance_rad_ = 0.05;
  ros::WallTime start_;
  ros::Subscriber search_status_, pose_status_, estimate_sub_, cells_sub_, truth_sub_;
  ros::WallTimer timer_;
  geometry_msgs::PoseStamped::ConstPtr estimate_;
  active_pose_estimation::GroundTruth::ConstPtr cells_, truth_;
  int exit_code_ = -1;
};

}  // namespace ape_nodes
