// search_node: the 2D Active Visual Search (Hellwig et al. IV-A) on the ROS graph: an
// ape::SearchEpisode driven by the camera's images, the world behind topics, TF and the
// Move service (nodes/estimator_node.h has what it shares with pose_estimation_node).
//
// Subscribes (relative names):
//   camera/rgb/image_raw    sensor_msgs/Image, rgb8 or bgr8 (image_transport); others are
//                           rejected with a throttled error
//   camera/rgb/camera_info  sensor_msgs/CameraInfo (ROS pixel-centre cx, cy)
//   TF                      ~table_frame -> the image's frame at the image's stamp
// Calls:
//   ~move_service ("sim/move")  active_pose_estimation/Move, one call per planned step
// Publishes:
//   search/belief           active_pose_estimation/BeliefArray, latched, frame ~table_frame:
//                           once, when the belief is terminal or the step budget is spent
//   ~markers                visualization_msgs/MarkerArray, frame ~table_frame, after each
//                           step: the map by cell value, the particle density per cell, the
//                           camera footprint
//   ~status                 std_msgs/String "phase=search step=N cell=(x,y) particles=K
//                           entropy_bits=H top_share=S distinct=D planning_ms=P latency_ms=L"
//
// The search starts on the first image that passes the gate, over the camera's cell. The
// node is told which object to look for (~object); it never reads sim/ground_truth. The
// latency of a step (image arrival to the move call, minus the planning time) is logged at
// DEBUG; its median at INFO when the search ends.
//
// Parameters: those of estimator_node.h, and
//   ~object (string, required)         the target's name in the object library
//   ~observation ("grid" | "binary")   overrides the configuration's search.observation
#pragma once

#include <memory>
#include <string>

#include <image_transport/image_transport.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>

#include "active_pose_estimation/nodes/estimator_node.h"
#include "active_pose_estimation/search/search_episode.h"

namespace ape_nodes {

class SearchNode : public EstimatorNode {
 public:
  /// Throws std::invalid_argument / std::runtime_error with one clear message for a bad
  /// parameter, an unreadable config file or an unknown object.
  SearchNode(ros::NodeHandle nh, ros::NodeHandle private_nh);

  bool done() const { return done_; }

 private:
  void onImage(const sensor_msgs::ImageConstPtr& image);
  void publishMarkers(const std_msgs::Header& header) override;
  /// Publishes the latched search/belief and stops.
  void finish() override;

  std::string object_;
  std::unique_ptr<ape::SearchEpisode> search_;
  image_transport::ImageTransport it_;
  image_transport::Subscriber image_sub_;
  ros::Publisher belief_pub_, markers_pub_;
  bool done_ = false;
};

}  // namespace ape_nodes
