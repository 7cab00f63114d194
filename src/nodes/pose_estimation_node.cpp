// pose_estimation_node: the 3D active pose estimation on the ROS graph (see nodes/pose_estimation_node.h).
#include "active_pose_estimation/nodes/pose_estimation_node.h"
#include "active_pose_estimation/nodes/node_main.h"

int main(int argc, char** argv) {
  return ape_nodes::runNode<ape_nodes::PoseEstimationNode>(argc, argv, "pose_estimation_node");
}
