#include "active_pose_estimation/nodes/estimate_reporter.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "active_pose_estimation/nodes/estimate_check.h"
#include "active_pose_estimation/nodes/node_params.h"

namespace ape_nodes {

EstimateReporter::EstimateReporter(ros::NodeHandle nh, ros::NodeHandle pnh) {
  std::string objects;
  readParam(pnh, "objects", &objects);
  readParam(pnh, "cell_size_m", &cell_size_m_);
  readParam(pnh, "timeout_s", &timeout_s_);
  readParam(pnh, "translation_tolerance_m", &translation_tolerance_m_);
  readParam(pnh, "rotation_tolerance_rad", &rotation_tolerance_rad_);
  if (!(cell_size_m_ > 0.0)) throw std::invalid_argument("~cell_size_m: must be > 0");
  if (!(timeout_s_ > 0.0)) throw std::invalid_argument("~timeout_s: must be > 0");
  if (!(translation_tolerance_m_ >= 0.0) || !(rotation_tolerance_rad_ >= 0.0))
    throw std::invalid_argument("~translation_tolerance_m, ~rotation_tolerance_rad: must be >= 0");
  library_ = ape::ObjectLibrary::loadFile(
      resolveConfigPath("objects", objects, "config/objects.yaml"));
  start_ = ros::WallTime::now();
  search_status_ = nh.subscribe<std_msgs::String>(
      "search_node/status", 50, [this](const std_msgs::String::ConstPtr& m) { onStatus("search", m); });
  pose_status_ = nh.subscribe<std_msgs::String>(
      "pose_estimation_node/status", 50,
      [this](const std_msgs::String::ConstPtr& m) { onStatus("pose", m); });
  estimate_sub_ = nh.subscribe<geometry_msgs::PoseStamped>(
      "pose/estimate", 1, [this](const geometry_msgs::PoseStamped::ConstPtr& m) {
        estimate_ = m;
        tryReport();
      });
  cells_sub_ = nh.subscribe<active_pose_estimation::GroundTruth>(
      "pose/estimate_cells", 1, [this](const active_pose_estimation::GroundTruth::ConstPtr& m) {
        cells_ = m;
        tryReport();
      });
  truth_sub_ = nh.subscribe<active_pose_estimation::GroundTruth>(
      "sim/ground_truth", 1, [this](const active_pose_estimation::GroundTruth::ConstPtr& m) {
        truth_ = m;
        tryReport();
      });
  timer_ = nh.createWallTimer(ros::WallDuration(timeout_s_), &EstimateReporter::onTimeout, this,
                              true);
}

void EstimateReporter::onStatus(const std::string& who, const std_msgs::String::ConstPtr& msg) {
  std::printf("[%7.2f s] %-6s %s\n", (ros::WallTime::now() - start_).toSec(), who.c_str(),
              msg->data.c_str());
  std::fflush(stdout);
}

void EstimateReporter::tryReport() {
  if (exit_code_ >= 0 || !estimate_ || !cells_ || !truth_) return;
  const double wall_s = (ros::WallTime::now() - start_).toSec();
  try {
    const EstimateCheck c = checkEstimate(*cells_, *estimate_, *truth_, library_, cell_size_m_);
    const bool ok = c.cells_equal && c.translation_m <= translation_tolerance_m_ &&
                    c.rotation_rad <= rotation_tolerance_rad_;
    std::printf("%s\nresult: %s, %.2f s wall time since the observer started\n", c.text.c_str(),
                ok ? "SUCCESS" : "FAILURE", wall_s);
    exit_code_ = ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::printf("result: FAILURE, cannot compare: %s\n", e.what());
    exit_code_ = 1;
  }
  std::fflush(stdout);
  ros::shutdown();
}

void EstimateReporter::onTimeout(const ros::WallTimerEvent&) {
  if (exit_code_ >= 0) return;
  std::printf("result: TIMEOUT after %.0f s (estimate %s, estimate cells %s, ground truth %s)\n",
              timeout_s_, estimate_ ? "in" : "missing", cells_ ? "in" : "missing",
              truth_ ? "in" : "missing");
  std::fflush(stdout);
  exit_code_ = 2;
  ros::shutdown();
}

}  // namespace ape_nodes
