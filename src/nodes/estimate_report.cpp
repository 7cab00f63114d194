// estimate_report: prints the pipeline's progress and its estimate against the ground truth
// (see nodes/estimate_reporter.h); the exit code tells success.
#include <exception>

#include <ros/ros.h>

#include "active_pose_estimation/nodes/estimate_reporter.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "estimate_report");
  ros::NodeHandle nh, private_nh("~");
  try {
    ape_nodes::EstimateReporter node(nh, private_nh);
    ros::spin();
    return node.exitCode() < 0 ? 2 : node.exitCode();
  } catch (const std::exception& e) {
    ROS_FATAL("estimate_report: %s", e.what());
    return 3;
  }
}
