// pose_estimation_node: the 3D Active Pose Estimation (Hellwig et al. IV-B) on the ROS graph:
// an ape::PoseEpisode per goal, started from a search's belief (pose/hand_off.h) and driven by
// the camera's point clouds, then an ICP refinement of the final discrete pose
// (nodes/estimator_node.h has what it shares with search_node).
//
// Action (private): ~estimate  active_pose_estimation/EstimatePose. The goal carries the
//   search's belief (a BeliefArray, e.g. SearchObject's result), and may set the step budget
//   and the planner seed. The belief is checked before it is trusted (the object in ~objects,
//   the configuration's grid, every particle's orientation, weight and voxels on the grid, at
//   most ape::kMaxHandOffParticles particles); a rejected one aborts the goal with the field
//   named. Feedback: EpisodeProgress per step. The result: succeeded when the terminal rule
//   or the settle rule ended the episode (no view changes the estimate), aborted otherwise
//   (stop: budget, move_failed, error), preempted on a cancel or a new goal; with the
//   estimate whenever the belief has one.
// Subscribes (relative names):
//   search/belief           active_pose_estimation/BeliefArray (latched); only with
//                           ~start_on_belief: a belief that arrives while no episode runs
//                           starts one (no action involved); a rejected one is logged with the
//                           field named, and the node waits for the next
//   camera/depth/points     sensor_msgs/PointCloud2 x y z rgb, optical frame, NaN = no return
//   camera/rgb/camera_info  sensor_msgs/CameraInfo (the cloud's intrinsics)
//   TF                      ~table_frame -> the cloud's frame at the cloud's stamp
// Calls:
//   ~move_service ("sim/move")  active_pose_estimation/Move
// Publishes (latched, frame ~table_frame), when an episode ends with an estimate, and in a
// passive episode after every view:
//   pose/estimate           geometry_msgs/PoseStamped: the object frame (perception/
//                           objectPose: origin at the glyph's cell (0, 0) corner) of the top
//                           hypothesis, refined by ICP of the model cloud onto the target
//                           points of every used cloud (the configuration's perception.icp)
//   pose/estimate_with_covariance  geometry_msgs/PoseWithCovarianceStamped: the same pose;
//                           the covariance (x y z, then rotation about x y z) is the belief's
//                           second moment about the estimate plus the fit's residual (rms
//                           squared; for rotation, over the cell size squared) on the diagonal:
//                           a spread to gate on, not a calibrated posterior
//   pose/estimate_cells     active_pose_estimation/GroundTruth: the estimated anchor,
//                           orientation, refined pose and voxels (the discrete estimate)
//   ~markers                visualization_msgs/MarkerArray: the 3D map's seen object voxels,
//                           the belief per voxel (relative, scale in the legend), the camera
//                           footprint, the estimate as an orange wireframe (the truth, drawn
//                           solid by sim_node, shows inside it); cleared when an episode starts
//   ~progress, /diagnostics (estimator_node.h)
// The estimate, its covariance and its confidence (the action result's) are the hierarchy's
// final estimate (hierarchy/estimate.h), as ape_experiment reports them: the confidence is the
// belief's share of the estimated voxels times the share of the observed target points within
// perception.icp.inlier_distance_m of the model at the final pose (0 when no target point was
// seen).
//
// Parameters: those of estimator_node.h, and
//   ~start_on_belief (bool, false)  start an episode from each search/belief (see above)
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <actionlib/server/simple_action_server.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>

#include "active_pose_estimation/BeliefArray.h"
#include "active_pose_estimation/EstimatePoseAction.h"
#include "active_pose_estimation/nodes/estimator_node.h"
#include "active_pose_estimation/pose/hand_off.h"
#include "active_pose_estimation/pose/pose_episode.h"

namespace ape_nodes {

class PoseEstimationNode : public EstimatorNode {
 public:
  /// Throws std::invalid_argument / std::runtime_error with one clear message.
  PoseEstimationNode(ros::NodeHandle nh, ros::NodeHandle private_nh);

 private:
  using Server = actionlib::SimpleActionServer<active_pose_estimation::EstimatePoseAction>;
  void onGoal();
  void onPreempt();
  void onBelief(const active_pose_estimation::BeliefArrayConstPtr& msg);
  /// Checks the belief and starts an episode from it; false (and *why) when it is rejected.
  bool start(const active_pose_estimation::BeliefArray& msg, uint64_t seed, int max_steps,
             std::string* why);
  void onCloud(const sensor_msgs::PointCloud2ConstPtr& cloud);
  void publishMarkers(const std_msgs::Header& header) override;
  void finishEpisode() override;
  void publishInterim() override;
  /// Refines and publishes the current estimate (topics, markers) and fills *result's pose
  /// fields; false when the belief has none.
  bool publishEstimate(active_pose_estimation::EstimatePoseResult* result);
  void publishFeedback(const active_pose_estimation::EpisodeProgress& progress) override;

  bool start_on_belief_ = false;
  ape::BeliefHandOff handoff_;
  std::unique_ptr<ape::PoseEpisode> pose_;
  std::vector<Eigen::Vector3d> target_points_;  ///< table frame, every used cloud

  ros::Subscriber belief_sub_, cloud_sub_;
  ros::Publisher estimate_pub_, covariance_pub_, cells_pub_, markers_pub_;
  Server server_;
};

}  // namespace ape_nodes
