// pose_estimation_node: the 3D active pose estimation on the ROS graph (see nodes/pose_estimation_node.h).
#include <exception>

#include <ros/ros.h>

#include "active_pose_estimation/nodes/pose_estimation_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "pose_estimation_node");
  ros::NodeHandle nh, private_nh("~");  // outlive the node, so the fatal message gets out
  try {
    ape_nodes::PoseEstimationNode node(nh, private_nh);
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("pose_estimation_node: %s", e.what());
    return 1;
  }
  return 0;
}
