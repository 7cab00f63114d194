// The main() of every node: init, construct, spin; a construction error (a bad parameter, a
// missing file) is one FATAL line naming the node, and exit code 1.
#pragma once

#include <exception>

#include <ros/ros.h>

namespace ape_nodes {

template <class Node>
int runNode(int argc, char** argv, const char* name) {
  ros::init(argc, argv, name);
  // The handles outlive the node: destroying the last one shuts ROS (and its logging) down,
  // and the fatal message below must still get out.
  ros::NodeHandle nh, private_nh("~");
  try {
    Node node(nh, private_nh);
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("%s: %s", name, e.what());
    return 1;
  }
  return 0;
}

}  // namespace ape_nodes
