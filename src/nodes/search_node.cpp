// search_node: the 2D active visual search on the ROS graph (see nodes/search_node.h).
#include <exception>

#include <ros/ros.h>

#include "active_pose_estimation/nodes/search_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "search_node");
  ros::NodeHandle nh, private_nh("~");  // outlive the node, so the fatal message gets out
  try {
    ape_nodes::SearchNode node(nh, private_nh);
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("search_node: %s", e.what());
    return 1;
  }
  return 0;
}
