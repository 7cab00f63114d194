// search_node: the 2D active visual search on the ROS graph (see nodes/search_node.h).
#include "active_pose_estimation/nodes/search_node.h"
#include "active_pose_estimation/nodes/node_main.h"

int main(int argc, char** argv) {
  return ape_nodes::runNode<ape_nodes::SearchNode>(argc, argv, "search_node");
}
