#include "active_pose_estimation/nodes/move_caller.h"

#include "active_pose_estimation/Move.h"
#include "active_pose_estimation/core/grid_moves.h"

namespace ape_nodes {

MoveCaller::MoveCaller(ros::NodeHandle& nh, const std::string& service, std::string who)
    : client_(nh.serviceClient<active_pose_estimation::Move>(service)), who_(std::move(who)) {}

bool MoveCaller::call(int action) {
  pending_action_ = -1;
  active_pose_estimation::Move srv;
  srv.request.direction = static_cast<uint8_t>(action);
  min_stamp_ = ros::Time::now();
  if (!client_.call(srv)) {
    ROS_ERROR_THROTTLE(5.0, "%s: %s call failed (no server?), retrying on the next view",
                       who_.c_str(), client_.getService().c_str());
    pending_action_ = action;
    return false;
  }
  if (!srv.response.success) {
    ROS_ERROR("%s: move %s refused: %s; stopping", who_.c_str(), ape::actionName(action),
              srv.response.message.c_str());
    return false;
  }
  ++steps_;
  last_action_ = action;
  expected_cell_ = ape::Cell2{srv.response.cell_x, srv.response.cell_y};
  moved_ = true;
  return true;
}

}  // namespace ape_nodes
