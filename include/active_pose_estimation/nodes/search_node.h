// search_node: the 2D Active Visual Search (Hellwig et al. §IV-A) on the ROS graph, SPEC §5.
// The ROS face of ape::SearchModel + pomcp::Planner<SearchModel>: the same loop as
// search/search_episode.h, with the world behind topics, TF and the sim/move service.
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
//                           entropy_bits=H top_share=S planning_ms=P latency_ms=L"
//
// An image is used only when it was stamped after the last move request was sent and TF puts
// its camera over the cell the move answered (the simulator re-publishes the old view on a
// timer, so the stamp alone would not exclude a stale view). The node is told which object
// to look for (~object); it never reads sim/ground_truth. Missing TF: a throttled warning and
// the image is skipped. The latency of a step (image arrival to the move call, minus the
// planning time) is logged at DEBUG; its median at INFO when the search ends.
//
// Parameters (private, read once, checked at start-up; a bad one stops the node with one
// message naming it, see config/search_node.yaml):
//   ~search_config (string, <pkg>/config/search.yaml)   search options
//   ~perception_config (string, <pkg>/config/perception.yaml)
//   ~objects (string, <pkg>/config/objects.yaml)
//   ~object (string, required)         the target's name in the object library
//   ~observation ("grid" | "binary", grid)
//   ~placement ("flat" | "upright" | "any", any): the poses the belief admits
//   ~n_sim (int >= 1, 200), ~particles (int >= 1, 200), ~seed (int >= 0, 1)
//   ~max_steps (int >= 0, 0: the search options' budget)
//   ~move_service (string, "sim/move"), ~table_frame (string, "table")
//   ~tf_timeout_s (double > 0, 0.5)    wait for TF at the image stamp
//   ~min_step_period_s (double >= 0, 0) at least this long between moves (demos, rviz)
//
// Threading: all callbacks on the single ros::spin() thread (the move call blocks it, which
// queues the images of the new view); the TF listener has its own thread.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <image_transport/image_transport.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "active_pose_estimation/core/object_library.h"
#include "active_pose_estimation/nodes/move_caller.h"
#include "active_pose_estimation/nodes/node_params.h"
#include "active_pose_estimation/perception/perception.h"
#include "active_pose_estimation/search/search_episode.h"
#include "active_pose_estimation/search/search_options.h"

namespace ape_nodes {

struct SearchNodeOptions : PlannerNodeOptions {
  std::string object;  ///< required: the letter to look for
  std::string observation = "grid";
  double min_step_period_s = 0.0;  ///< > 0: at least this long between moves (for watching)

  /// Reads the private parameters over the defaults, resolves the package paths, validates.
  /// Throws std::invalid_argument naming the parameter.
  static SearchNodeOptions load(const ros::NodeHandle& private_nh);
  void validate() const;
};

class SearchNode {
 public:
  /// Throws std::invalid_argument / std::runtime_error with one clear message for a bad
  /// parameter, an unreadable config file or an unknown object.
  SearchNode(ros::NodeHandle nh, ros::NodeHandle private_nh);

  bool done() const { return done_; }

 private:
  void onCameraInfo(const sensor_msgs::CameraInfoConstPtr& info);
  void onImage(const sensor_msgs::ImageConstPtr& image);
  /// Publishes markers and status of the current belief.
  void publishProgress(const ape::SearchModel::BeliefSummary& summary, double planning_ms,
                       double latency_ms);
  /// Publishes the latched search/belief and stops.
  void finish(const ape::SearchModel::BeliefSummary& summary);
  /// Calls the move service through mover_; true when the move was made.
  bool callMove(int action);

  SearchNodeOptions options_;
  ros::NodeHandle nh_, private_nh_;
  ape::ObjectLibrary library_;
  ape::SearchOptions search_options_;
  ape::perception::PerceptionOptions perception_options_;

  std::unique_ptr<ape::PoseSpace> poses_;
  std::unique_ptr<ape::SearchModel> model_;
  std::unique_ptr<ape::SearchPlanner> planner_;

  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  image_transport::ImageTransport it_;
  image_transport::Subscriber image_sub_;
  ros::Subscriber info_sub_;
  ros::Publisher belief_pub_, markers_pub_, status_pub_;
  MoveCaller mover_;

  bool have_intrinsics_ = false;
  ape::Intrinsics intrinsics_;
  int max_steps_ = 0;
  ros::WallTime last_move_;
  bool done_ = false;
  std::vector<double> latencies_ms_;
};

}  // namespace ape_nodes
