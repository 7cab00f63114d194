// pose_estimation_node: the 3D Active Pose Estimation (Hellwig et al. IV-B) on the ROS graph:
// an ape::PoseEpisode started from the search's belief (pose/hand_off.h) and driven by the
// camera's point clouds, then an ICP refinement of the final discrete pose
// (nodes/estimator_node.h has what it shares with search_node).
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
//                           points seen in every used cloud (the configuration's
//                           perception.icp, as ape_experiment)
//   pose/estimate_cells     active_pose_estimation/GroundTruth: the estimated anchor,
//                           orientation, refined pose and voxels (the discrete estimate)
//   ~markers                visualization_msgs/MarkerArray: the 3D map's seen object voxels,
//                           the belief per voxel, the camera footprint, the estimated object
//   ~status                 std_msgs/String "phase=pose step=N ..." as search_node's
//
// Parameters: those of estimator_node.h.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>

#include "active_pose_estimation/BeliefArray.h"
#include "active_pose_estimation/nodes/estimator_node.h"
#include "active_pose_estimation/pose/hand_off.h"
#include "active_pose_estimation/pose/pose_episode.h"

namespace ape_nodes {

class PoseEstimationNode : public EstimatorNode {
 public:
  /// Throws std::invalid_argument / std::runtime_error with one clear message.
  PoseEstimationNode(ros::NodeHandle nh, ros::NodeHandle private_nh);

 private:
  void onBelief(const active_pose_estimation::BeliefArrayConstPtr& msg);
  void onCloud(const sensor_msgs::PointCloud2ConstPtr& cloud);
  /// Builds the episode over `cell` from the hand-off; false (and done) on failure.
  bool start(ape::Cell2 cell);
  void publishMarkers(const std_msgs::Header& header) override;
  void finish() override;

  bool have_handoff_ = false;
  ape::BeliefHandOff handoff_;
  std::unique_ptr<ape::PoseEpisode> pose_;
  std::vector<Eigen::Vector3d> target_points_;  ///< table frame, every used cloud

  ros::Subscriber belief_sub_, cloud_sub_;
  ros::Publisher estimate_pub_, cells_pub_, markers_pub_;
  bool done_ = false;
};

}  // namespace ape_nodes
