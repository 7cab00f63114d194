#include "active_pose_estimation/nodes/find_object_server.h"

#include <cmath>
#include <stdexcept>

#include "active_pose_estimation/core/rng.h"
#include "active_pose_estimation/nodes/node_params.h"

namespace ape_nodes {
FindObjectOptions FindObjectOptions::load(const ros::NodeHandle& nh) {
  refuseUnknownParams(nh, {"search_action", "estimate_action", "cancel_timeout_s"});
  FindObjectOptions o;
  readParam(nh, "search_action", &o.search_action);
  readParam(nh, "estimate_action", &o.estimate_action);
  readParam(nh, "cancel_timeout_s", &o.cancel_timeout_s);
  if (o.search_action.empty()) throw std::invalid_argument("~search_action: must not be empty");
  if (o.estimate_action.empty())
    throw std::invalid_argument("~estimate_action: must not be empty");
  if (!(o.cancel_timeout_s > 0.0) || !std::isfinite(o.cancel_timeout_s))
    throw std::invalid_argument("~cancel_timeout_s: must be a finite number > 0");
  return o;
}

FindObjectServer::FindObjectServer(ros::NodeHandle nh, ros::NodeHandle private_nh)
    : options_(FindObjectOptions::load(private_nh)),
      nh_(nh),
      search_(nh_, options_.search_action, false),
      pose_(nh_, options_.estimate_action, false),
      server_(nh_, "find_object", false) {
  server_.registerGoalCallback([this] { onGoal(); });
  server_.registerPreemptCallback([this] { onPreempt(); });
  timer_ = nh_.createWallTimer(ros::WallDuration(0.2), &FindObjectServer::onTimer, this);
  ROS_INFO("find_object_node: waiting for %s and %s",
           nh_.resolveName(options_.search_action).c_str(),
           nh_.resolveName(options_.estimate_action).c_str());
}

void FindObjectServer::onTimer(const ros::WallTimerEvent&) {
  if (!started_ && search_.isServerConnected() && pose_.isServerConnected()) {
    server_.start();
    started_ = true;
    ROS_INFO("find_object_node: ready for goals on %s", nh_.resolveName("find_object").c_str());
  }
  if (cancelling_ && (ros::WallTime::now() - cancel_since_).toSec() > options_.cancel_timeout_s) {
    ROS_WARN("find_object_node: no answer to the cancel within %.1f s", options_.cancel_timeout_s);
    result_.message = "cancelled (the phase did not answer the cancel)";
    finish(false, result_.message);
  }
}

void FindObjectServer::onGoal() {
  const auto goal = server_.acceptNewGoal();
  if (!goal) return;
  goal_ = *goal;
  result_ = active_pose_estimation::FindObjectResult();
  cancelling_ = false;
  if (!search_.isServerConnected() || !pose_.isServerConnected()) {
    stage_ = Stage::kSearch;  // so that finish() answers it
    finish(false, std::string("the action ") +
                      nh_.resolveName(search_.isServerConnected() ? options_.estimate_action
                                                                  : options_.search_action) +
                      " is not available");
    return;
  }
  active_pose_estimation::SearchObjectGoal g;
  g.object = goal_.object;
  g.observation = goal_.observation;
  g.max_steps = goal_.max_search_steps;
  g.seed = goal_.seed != 0 ? ape::Rng::derive(goal_.seed, ape::SeedStream::kSearchPlanner) : 0;
  stage_ = Stage::kSearch;
  ROS_INFO("find_object_node: goal '%s': search", goal_.object.c_str());
  search_.sendGoal(
      g, [this](const auto& state, const auto& result) { onSearchDone(state, result); },
      SearchClient::SimpleActiveCallback(),
      [this](const active_pose_estimation::SearchObjectFeedbackConstPtr& f) {
        if (!server_.isActive()) return;
        active_pose_estimation::FindObjectFeedback out;
        out.progress = f->progress;
        server_.publishFeedback(out);
      });
}

void FindObjectServer::onPreempt() {
  if (stage_ == Stage::kIdle) {
    if (server_.isActive()) server_.setPreempted(result_, "cancelled");
    return;
  }
  cancelling_ = true;
  cancel_since_ = ros::WallTime::now();
  if (stage_ == Stage::kSearch) search_.cancelGoal();
  if (stage_ == Stage::kPose) pose_.cancelGoal();
}

void FindObjectServer::onSearchDone(const actionlib::SimpleClientGoalState& state,
                                    const active_pose_estimation::SearchObjectResultConstPtr& r) {
  if (stage_ != Stage::kSearch) return;
  if (r) {
    result_.search_stop = r->stop;
    result_.search_steps = r->steps;
  }
  if (cancelling_ || state == actionlib::SimpleClientGoalState::PREEMPTED) {
    finish(false, "cancelled during the search");
    return;
  }
  if (state != actionlib::SimpleClientGoalState::SUCCEEDED || !r) {
    const std::string why = r && !r->message.empty() ? r->message : state.getText();
    finish(false, "the search ended without finding '" + goal_.object + "' (" +
                      (r ? r->stop : state.toString()) + "): " + why);
    return;
  }
  active_pose_estimation::EstimatePoseGoal g;
  g.belief = r->belief;
  g.max_steps = goal_.max_pose_steps;
  g.seed = goal_.seed != 0 ? ape::Rng::derive(goal_.seed, ape::SeedStream::kPosePlanner) : 0;
  stage_ = Stage::kPose;
  ROS_INFO("find_object_node: goal '%s': found after %d steps; pose estimation",
           goal_.object.c_str(), r->steps);
  pose_.sendGoal(
      g, [this](const auto& state, const auto& result) { onPoseDone(state, result); },
      PoseClient::SimpleActiveCallback(),
      [this](const active_pose_estimation::EstimatePoseFeedbackConstPtr& f) {
        if (!server_.isActive()) return;
        active_pose_estimation::FindObjectFeedback out;
        out.progress = f->progress;
        server_.publishFeedback(out);
      });
}

void FindObjectServer::onPoseDone(const actionlib::SimpleClientGoalState& state,
                                  const active_pose_estimation::EstimatePoseResultConstPtr& r) {
  if (stage_ != Stage::kPose) return;
  if (r) {
    result_.pose_stop = r->stop;
    result_.pose_steps = r->steps;
    result_.pose = r->pose;
    result_.pose_with_covariance = r->pose_with_covariance;
    result_.confidence = r->confidence;
    result_.cells = r->cells;
  }
  if (cancelling_ || state == actionlib::SimpleClientGoalState::PREEMPTED) {
    finish(false, "cancelled during the pose estimation");
    return;
  }
  const bool ok = state == actionlib::SimpleClientGoalState::SUCCEEDED && r &&
                  !r->cells.voxel_x.empty();
  if (ok) {
    finish(true, "found '" + goal_.object + "' and estimated its pose (confidence " +
                     std::to_string(r->confidence).substr(0, 5) + ")");
  } else {
    const std::string why = r && !r->message.empty() ? r->message : state.getText();
    finish(false, "the pose estimation ended without an estimate it could stand by (" +
                      (r ? r->stop : state.toString()) + "): " + why);
  }
}

void FindObjectServer::finish(bool success, const std::string& message) {
  const bool cancelled = cancelling_;
  stage_ = Stage::kIdle;
  cancelling_ = false;
  result_.success = success;
  result_.message = message;
  ROS_INFO("find_object_node: goal '%s': %s", goal_.object.c_str(), message.c_str());
  if (!server_.isActive()) return;
  if (cancelled || server_.isPreemptRequested())
    server_.setPreempted(result_, message);
  else if (success)
    server_.setSucceeded(result_, message);
  else
    server_.setAborted(result_, message);
}

}  // namespace ape_nodes
