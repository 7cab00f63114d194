// search_node: the 2D Active Visual Search (Hellwig et al. IV-A) on the ROS graph: an
// ape::SearchEpisode per goal of its action, driven by the camera's images, the world behind
// topics, TF and the Move service (nodes/estimator_node.h has what it shares with
// pose_estimation_node: episodes, active and passive mode, the gate, faults, diagnostics).
//
// Action (private): ~search  active_pose_estimation/SearchObject. The goal names the object
//   (a name in ~objects; else the goal is aborted at once) and may set the observation kind,
//   the step budget and the planner seed. Feedback: EpisodeProgress per step. The result:
//   succeeded when the search's stop rules ended it (terminal: the footprint found and
//   confirmed; settled: found, and the latest views changed nothing), aborted otherwise
//   (stop: budget, move_failed, error), preempted on a cancel or a new goal; each with the
//   belief, the believed footprint and the steps.
// Subscribes (relative names):
//   camera/rgb/image_raw    sensor_msgs/Image, rgb8 or bgr8 (image_transport); others are
//                           rejected with a throttled error
//   camera/rgb/camera_info  sensor_msgs/CameraInfo (ROS pixel-centre cx, cy)
//   TF                      ~table_frame -> the image's frame at the image's stamp
// Calls:
//   ~move_service ("sim/move")  active_pose_estimation/Move, one call per planned step
// Publishes:
//   search/belief           active_pose_estimation/BeliefArray, latched, frame ~table_frame:
//                           when an episode ends (any stop), the belief for the pose estimation
//   ~markers                visualization_msgs/MarkerArray, frame ~table_frame, after each
//                           step: the map by cell value, the belief per cell (relative to the
//                           most believed cell, with its share in the legend), the camera's
//                           footprint; cleared when an episode starts
//   ~progress, /diagnostics (estimator_node.h)
//
// The node never reads sim/ground_truth.
//
// Parameters: those of estimator_node.h.
#pragma once

#include <memory>
#include <string>

#include <actionlib/server/simple_action_server.h>
#include <image_transport/image_transport.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>

#include "active_pose_estimation/SearchObjectAction.h"
#include "active_pose_estimation/nodes/estimator_node.h"
#include "active_pose_estimation/search/search_episode.h"

namespace ape_nodes {

class SearchNode : public EstimatorNode {
 public:
  /// Throws std::invalid_argument / std::runtime_error with one clear message for a bad
  /// parameter or an unreadable config file.
  SearchNode(ros::NodeHandle nh, ros::NodeHandle private_nh);

 private:
  using Server = actionlib::SimpleActionServer<active_pose_estimation::SearchObjectAction>;
  void onGoal();
  void onPreempt();
  void onImage(const sensor_msgs::ImageConstPtr& image);
  void publishMarkers(const std_msgs::Header& header) override;
  void clearMarkers();
  void finishEpisode() override;
  void publishFeedback(const active_pose_estimation::EpisodeProgress& progress) override;

  std::string object_;  ///< the running goal's target
  std::unique_ptr<ape::SearchEpisode> search_;
  image_transport::ImageTransport it_;
  image_transport::Subscriber image_sub_;
  ros::Publisher belief_pub_, markers_pub_;
  Server server_;
};

}  // namespace ape_nodes
