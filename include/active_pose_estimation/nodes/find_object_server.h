// find_object_node: the hierarchy as one action. It serves find_object
// (active_pose_estimation/FindObject) by chaining the estimators' own actions: a SearchObject
// goal to search_node, and, when the search ends by its stop rules (terminal or settled), an
// EstimatePose goal with the search's belief to pose_estimation_node (the headless tool runs
// the pose phase on the same condition). It holds no model of its own.
//
// Action: find_object (relative name). The goal names the object; the observation kind and
//   the budgets of both phases may be set; seed != 0 is the episode seed: the search's planner
//   draws from its kSearchPlanner stream, the pose estimation's from its kPosePlanner stream
//   (core/rng.h SeedStream), as in ape_experiment's episodes; 0 leaves them to the nodes. Feedback: each phase's EpisodeProgress.
//   Result: succeeded when both phases ended by their stop rules with an estimate; aborted
//   otherwise (search_stop / pose_stop say why, message in words); preempted on a cancel or
//   a new goal: the running phase's goal is cancelled, and the result follows its answer, or
//   ~cancel_timeout_s later without one.
//   The server starts once both estimators' actions are there (find_object's clients can wait
//   for it); a goal while one of them is gone is aborted, saying which.
// Parameters (private, checked at start-up):
//   ~search_action (string, "search_node/search")
//   ~estimate_action (string, "pose_estimation_node/estimate")
//   ~cancel_timeout_s (double > 0, 2.0)
#pragma once

#include <string>

#include <actionlib/client/simple_action_client.h>
#include <actionlib/server/simple_action_server.h>
#include <ros/ros.h>

#include "active_pose_estimation/EstimatePoseAction.h"
#include "active_pose_estimation/FindObjectAction.h"
#include "active_pose_estimation/SearchObjectAction.h"

namespace ape_nodes {

struct FindObjectOptions {
  std::string search_action = "search_node/search";
  std::string estimate_action = "pose_estimation_node/estimate";
  double cancel_timeout_s = 2.0;
  /// Reads and checks the private parameters; throws std::invalid_argument naming one.
  static FindObjectOptions load(const ros::NodeHandle& private_nh);
};

class FindObjectServer {
 public:
  /// Throws std::invalid_argument naming a bad parameter.
  FindObjectServer(ros::NodeHandle nh, ros::NodeHandle private_nh);

 private:
  using Server = actionlib::SimpleActionServer<active_pose_estimation::FindObjectAction>;
  using SearchClient = actionlib::SimpleActionClient<active_pose_estimation::SearchObjectAction>;
  using PoseClient = actionlib::SimpleActionClient<active_pose_estimation::EstimatePoseAction>;
  enum class Stage { kIdle, kSearch, kPose };

  void onGoal();
  void onPreempt();
  void onSearchDone(const actionlib::SimpleClientGoalState& state,
                    const active_pose_estimation::SearchObjectResultConstPtr& result);
  void onPoseDone(const actionlib::SimpleClientGoalState& state,
                  const active_pose_estimation::EstimatePoseResultConstPtr& result);
  void onTimer(const ros::WallTimerEvent&);
  /// Ends the goal: preempted (a cancel), succeeded or aborted.
  void finish(bool success, const std::string& message);

  FindObjectOptions options_;
  ros::NodeHandle nh_;
  SearchClient search_;
  PoseClient pose_;
  Server server_;
  ros::WallTimer timer_;
  bool started_ = false;

  Stage stage_ = Stage::kIdle;
  active_pose_estimation::FindObjectGoal goal_;
  active_pose_estimation::FindObjectResult result_;
  bool cancelling_ = false;
  ros::WallTime cancel_since_;
};

}  // namespace ape_nodes
