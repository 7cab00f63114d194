// pose_estimation_node: the 3D Active Pose Estimation (Hellwig et al. §IV-B) on the ROS graph,
// SPEC §5. The ROS face of ape::PoseModel + pomcp::Planner<PoseModel>, started from the
// search's belief (pose/hand_off.h), the loop of pose/pose_episode.h, then an ICP refinement.
//
// Subscribes (relative names):
//   search/belief           active_pose_estimation/BeliefArray (latched): the 2D belief and
//                           map; nothing happens before it arrives; a malformed one is
//                           rejected with an error naming the field
//   camera/depth/points     sensor_msgs/PointCloud2 x y z rgb, optical frame, NaN = no return
//   camera/rgb/camera_info  sensor_msgs/CameraInfo (the cloud's intrinsics)
//   TF                      ~table_frame -> the cloud's frame at the cloud's stamp
// Calls:
//   ~move_service ("sim/move")  active_pose_estimation/Move
// Publishes (latched, frame ~table_frame):
//   pose/estimate           geometry_msgs/PoseStamped: the object frame (perception/
//                           objectPose: origin at the glyph's cell (0, 0) corner) of the top
//                           hypothesis, refined by ICP of the model cloud onto the target
//                           points seen in every used cloud
//   pose/estimate_cells     active_pose_estimation/GroundTruth: the estimated anchor,
//                           orientation, refined pose and voxels (the discrete estimate)
//   ~markers                visualization_msgs/MarkerArray: the 3D map's seen object voxels,
//                           the belief per voxel, the camera footprint, the estimated object
//   ~status                 std_msgs/String "phase=pose step=N ..." as search_node's
//
// Stale clouds, missing TF and wrong data are handled as in search_node (nodes/search_node.h).
//
// Parameters (private, checked at start-up; see config/pose_estimation_node.yaml):
//   ~search_config, ~perception_config, ~objects   as search_node
//   ~placement ("any" | "flat" | "upright", any)   the 3D pose hypotheses
//   ~n_sim (int >= 1, 200), ~particles (int >= 1, 200), ~seed (int >= 0, 1)
//   ~max_steps (int >= 0, 0: 50, SPEC §1)
//   ~icp_max_iterations (int >= 1, 50), ~icp_max_correspondence_m (double > 0, 0.01)
//   ~icp_max_correction_m (double > 0, 0.01): a larger ICP correction is discarded
//   ~move_service ("sim/move"), ~table_frame ("table"), ~tf_timeout_s (double > 0, 0.5)
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "active_pose_estimation/BeliefArray.h"
#include "active_pose_estimation/core/object_library.h"
#include "active_pose_estimation/nodes/move_caller.h"
#include "active_pose_estimation/nodes/node_params.h"
#include "active_pose_estimation/perception/perception.h"
#include "active_pose_estimation/pose/hand_off.h"
#include "active_pose_estimation/pose/pose_model.h"

namespace ape_nodes {

struct PoseNodeOptions : PlannerNodeOptions {
  int icp_max_iterations = 50;
  double icp_max_correspondence_m = 0.01;
  double icp_max_correction_m = 0.01;

  /// Throws std::invalid_argument naming the parameter.
  static PoseNodeOptions load(const ros::NodeHandle& private_nh);
  void validate() const;
};

class PoseEstimationNode {
 public:
  /// Throws std::invalid_argument / std::runtime_error with one clear message.
  PoseEstimationNode(ros::NodeHandle nh, ros::NodeHandle private_nh);

 private:
  void onBelief(const active_pose_estimation::BeliefArrayConstPtr& msg);
  void onCameraInfo(const sensor_msgs::CameraInfoConstPtr& info);
  void onCloud(const sensor_msgs::PointCloud2ConstPtr& cloud);
  /// Builds model, planner and belief for a start cell; false (and done) on failure.
  bool start(ape::Cell2 cell);
  void publishProgress(const ape::PoseModel::BeliefSummary& summary, double planning_ms,
                       double latency_ms);
  void finish(const ape::PoseModel::BeliefSummary& summary);

  PoseNodeOptions options_;
  ros::NodeHandle nh_, private_nh_;
  ape::ObjectLibrary library_;
  ape::PoseOptions pose_options_;
  ape::perception::PerceptionOptions perception_options_;

  bool have_handoff_ = false;
  ape::BeliefHandOff handoff_;
  std::unique_ptr<ape::PoseSpace3D> poses_;
  std::unique_ptr<ape::PoseModel> model_;
  std::unique_ptr<ape::pomcp::Planner<ape::PoseModel>> planner_;
  std::vector<Eigen::Vector3d> target_points_;  ///< table frame, every used cloud

  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  ros::Subscriber belief_sub_, info_sub_, cloud_sub_;
  ros::Publisher estimate_pub_, cells_pub_, markers_pub_, status_pub_;
  MoveCaller mover_;

  bool have_intrinsics_ = false;
  ape::Intrinsics intrinsics_;
  bool done_ = false;
  std::vector<double> latencies_ms_;
};

}  // namespace ape_nodes
