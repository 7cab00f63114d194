// sim_node: the simulated Panda + RGB-D camera over the table (see nodes/sim_node.h).
#include "active_pose_estimation/nodes/sim_node.h"
#include "active_pose_estimation/nodes/node_main.h"

int main(int argc, char** argv) {
  return ape_nodes::runNode<ape_nodes::SimNode>(argc, argv, "sim_node");
}
