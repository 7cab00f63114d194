// sim_node: the simulated Panda + RGB-D camera over the table (see nodes/sim_node.h).
#include <exception>

#include <ros/ros.h>

#include "active_pose_estimation/nodes/sim_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "sim_node");
  // The handles outlive the node: destroying the last one shuts ROS (and its logging) down,
  // and the fatal message below must still get out.
  ros::NodeHandle nh, private_nh("~");
  try {
    ape_nodes::SimNode node(nh, private_nh);
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("sim_node: %s", e.what());
    return 1;
  }
  return 0;
}
