// find_object_node: the hierarchy as one action (see nodes/find_object_server.h).
#include "active_pose_estimation/nodes/find_object_server.h"
#include "active_pose_estimation/nodes/node_main.h"

int main(int argc, char** argv) {
  return ape_nodes::runNode<ape_nodes::FindObjectServer>(argc, argv, "find_object_node");
}
