// The move service as the estimator nodes use it: calls sim/move (or any Move.srv server),
// keeps a move whose call failed for a retry, and tells which views show the state after the
// last move (stamped after the request, camera over the answered cell) — the simulator
// re-publishes its latest view on a timer, so a stamp check alone lets stale views through.
#pragma once

#include <string>

#include <ros/ros.h>

#include "active_pose_estimation/core/grid.h"

namespace ape_nodes {

class MoveCaller {
 public:
  MoveCaller() = default;
  // `who` names the node in log messages.
  MoveCaller(ros::NodeHandle& nh, const std::string& service, std::string who);

  // Requests the move. True when it was made. A failed call (no server) keeps the action
  // pending(); a refusal is logged and leaves nothing pending.
  bool call(int action);
  bool hasPending() const { return pending_action_ >= 0; }
  int pending() const { return pending_action_; }

  // False for a view stamped before the last move request.
  bool isFresh(const ros::Time& stamp) const { return stamp >= min_stamp_; }
  // False for a view of another cell than the last move answered (none yet: any cell).
  bool showsExpectedCell(ape::Cell2 cell) const { return !moved_ || cell == expected_cell_; }
  ape::Cell2 expectedCell() const { return expected_cell_; }

  // The move made since the last observation (-1: none); taking it clears it.
  int takeLastAction() {
    const int a = last_action_;
    last_action_ = -1;
    return a;
  }
  int steps() const { return steps_; }

 private:
  ros::ServiceClient client_;
  std::string who_;
  ros::Time min_stamp_;
  bool moved_ = false;
  ape::Cell2 expected_cell_;
  int last_action_ = -1;
  int pending_action_ = -1;
  int steps_ = 0;
};

}  // namespace ape_nodes
