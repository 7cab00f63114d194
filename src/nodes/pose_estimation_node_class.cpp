#include "active_pose_estimation/nodes/pose_estimation_node.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <visualization_msgs/MarkerArray.h>

#include "active_pose_estimation/GroundTruth.h"
#include "active_pose_estimation/hierarchy/estimate.h"
#include "active_pose_estimation/nodes/belief_message.h"
#include "active_pose_estimation/nodes/estimate_messages.h"
#include "active_pose_estimation/nodes/markers.h"
#include "active_pose_estimation/nodes/node_params.h"
#include "active_pose_estimation/nodes/sensor_decoding.h"
#include "active_pose_estimation/nodes/tf_helpers.h"
#include "active_pose_estimation/perception/perception.h"

namespace ape_nodes {

PoseEstimationNode::PoseEstimationNode(ros::NodeHandle nh, ros::NodeHandle private_nh)
    : EstimatorNode(nh, private_nh, "pose_estimation_node", Phase::kPose, {"start_on_belief"}),
      server_(private_nh, "estimate", false) {
  readParam(private_nh, "start_on_belief", &start_on_belief_);
  estimate_pub_ = nh_.advertise<geometry_msgs::PoseStamped>("pose/estimate", 1, true);
  covariance_pub_ = nh_.advertise<geometry_msgs::PoseWithCovarianceStamped>(
      "pose/estimate_with_covariance", 1, true);
  cells_pub_ = nh_.advertise<active_pose_estimation::GroundTruth>("pose/estimate_cells", 1, true);
  markers_pub_ = private_nh_.advertise<visualization_msgs::MarkerArray>("markers", 1, true);
  if (start_on_belief_)
    belief_sub_ = nh_.subscribe("search/belief", 1, &PoseEstimationNode::onBelief, this);
  cloud_sub_ = nh_.subscribe("camera/depth/points", 2, &PoseEstimationNode::onCloud, this);
  server_.registerGoalCallback([this] { onGoal(); });
  server_.registerPreemptCallback([this] { onPreempt(); });
  server_.start();
  const auto& p = config_.pose;
  ROS_INFO("pose_estimation_node: ready for goals on %s%s (placement %s, N_sim %d, K %d, "
           "budget %d)",
           private_nh_.resolveName("estimate").c_str(),
           start_on_belief_ ? " and beliefs on search/belief" : "", ape::toString(p.placement),
           p.planner.num_simulations, p.planner.num_particles, p.max_steps);
}

bool PoseEstimationNode::start(const active_pose_estimation::BeliefArray& msg, uint64_t seed,
                               int max_steps, std::string* why) {
  try {
    if (max_steps < 0) throw std::invalid_argument("max_steps: must be >= 0 (0: the configuration's)");
    ape::BeliefHandOff h = fromBeliefArray(msg);
    ape::validateHandOff(h, library_, config_.shared.grid);
    handoff_ = std::move(h);
  } catch (const std::exception& e) {
    *why = std::string("belief rejected: ") + e.what();
    return false;
  }
  pose_.reset();
  target_points_.clear();
  markers_pub_.publish(deleteAllMarkers());
  beginEpisode(seed, max_steps);
  ROS_INFO("pose_estimation_node: belief of '%s' with %zu particles", handoff_.object.c_str(),
           handoff_.particles.size());
  return true;
}

void PoseEstimationNode::onGoal() {
  // End a running episode before accepting: its result belongs to the goal (or the topic's
  // belief) that started it. After acceptNewGoal() the new goal is the active one, and it was
  // answered "cancelled: a goal took over" in the old episode's place (test_node_io).
  if (running()) endEpisode(ape::pomcp::StopReason::kCancelled, "a goal took over");
  const auto goal = server_.acceptNewGoal();
  if (!goal) return;
  std::string why;
  if (!start(goal->belief, goal->seed, goal->max_steps, &why)) {
    ROS_ERROR("pose_estimation_node: goal refused: %s", why.c_str());
    active_pose_estimation::EstimatePoseResult result;
    result.stop = "error";
    result.message = why;
    server_.setAborted(result, why);
  }
}

void PoseEstimationNode::onPreempt() { preemptEpisode(server_, pose_); }

void PoseEstimationNode::onBelief(const active_pose_estimation::BeliefArrayConstPtr& msg) {
  if (running()) {
    ROS_WARN("pose_estimation_node: search/belief ignored: an episode is running");
    return;
  }
  std::string why;
  if (!start(*msg, 0, 0, &why))
    ROS_ERROR("pose_estimation_node: search/belief %s; waiting for another", why.c_str());
}

void PoseEstimationNode::onCloud(const sensor_msgs::PointCloud2ConstPtr& cloud) {
  handleView(
      pose_, cloud->header, viewHash(cloud->data),
      [&](const View& view) {
        auto episode = std::make_unique<ape::PoseEpisode>(
            config_.shared, config_.pose, library_.get(handoff_.object), view.cell,
            std::vector<ape::Cell2>{}, episode_seed_, &handoff_, activeEpisode());
        if (view.cell != handoff_.agent)
          ROS_WARN("pose_estimation_node: the camera is over (%d, %d), the search ended at "
                   "(%d, %d)",
                   view.cell.x, view.cell.y, handoff_.agent.x, handoff_.agent.y);
        ROS_INFO("pose_estimation_node: start over cell (%d, %d) with %zu 3D particles",
                 view.cell.x, view.cell.y, episode->episode().planner().belief().particles.size());
        return episode;
      },
      [&](const View& view, ape::PoseObservation* obs) {
        try {
          const CloudArrays arrays = cloudArrays(*cloud);
          const ape::perception::CloudView cv{arrays.points.data(), arrays.rgb.data(),
                                              arrays.points.size()};
          *obs = ape::perception::voxelObservation(cv, view.camera_pose,
                                                   config_.shared.camera.intrinsics,
                                                   config_.shared, config_.perception);
          const auto points =
              ape::perception::targetPoints(cv, view.camera_pose, config_.shared.camera.intrinsics,
                                            config_.perception);
          target_points_.insert(target_points_.end(), points.begin(), points.end());
          return true;
        } catch (const std::exception& e) {
          skip(std::string("clouds rejected: ") + e.what());
          ROS_ERROR_THROTTLE(5.0, "pose_estimation_node: cloud rejected: %s", e.what());
          return false;
        }
      });
}

void PoseEstimationNode::publishMarkers(const std_msgs::Header& header) {
  if (!pose_) return;
  const ape::GridSpec& g = config_.shared.grid;
  const auto& belief = pose_->episode().planner().belief();
  std::vector<double> voxel_weight(g.numVoxels(), 0.0);
  for (size_t i = 0; i < belief.particles.size(); ++i)
    for (int v : pose_->poses()[belief.particles[i].hypothesis].voxel_list)
      if (v >= 0 && v < g.numVoxels()) voxel_weight[v] += belief.weights[i];
  std::vector<ape::Cell3> seen_object;
  const ape::Grid3D& map = pose_->model().map();
  for (int i = 0; i < map.size(); ++i)
    if (map[i] == ape::CellValue::kObject) seen_object.push_back(g.cell3(i));
  const ape::Cell2 c = pose_->model().agentCell();
  visualization_msgs::MarkerArray markers;
  markers.markers.push_back(mapMarker(map.level(0), g, header, "pose_map_level0", 0));
  for (auto& m : voxelDensityMarkers(voxel_weight, g, header, 1)) markers.markers.push_back(m);
  markers.markers.push_back(
      voxelMarker(seen_object, g, header, "seen_object_voxels", 2, {0.95f, 0.1f, 0.1f, 0.35f}));
  const ape::CameraSpec& camera = config_.shared.camera;
  const auto fp = ape::visibleCells(g, ape::cameraPoseOverCell(g, c, camera),
                                    camera.intrinsics);
  markers.markers.push_back(footprintMarker(fp, g, header, 3));
  markers_pub_.publish(markers);
}

void PoseEstimationNode::publishFeedback(const active_pose_estimation::EpisodeProgress& progress) {
  if (!server_.isActive()) return;
  active_pose_estimation::EstimatePoseFeedback f;
  f.progress = progress;
  server_.publishFeedback(f);
}

bool PoseEstimationNode::publishEstimate(active_pose_estimation::EstimatePoseResult* result) {
  if (!pose_) return false;
  const ape::GridSpec& g = config_.shared.grid;
  const std::optional<ape::PoseEstimate> e =
      ape::finalEstimate(*pose_, library_, g.cell_size_m, target_points_, config_.perception.icp);
  if (!e) return false;
  if (!e->refinement_error.empty())
    ROS_WARN("pose_estimation_node: ICP failed, the discrete pose is kept: %s",
             e->refinement_error.c_str());
  else if (!e->refined.corrected && !target_points_.empty())
    ROS_DEBUG("pose_estimation_node: ICP correction discarded (converged %d, %.4f m, %.2f deg)",
              e->refined.icp.converged ? 1 : 0, e->refined.shift_m,
              e->refined.rotation_rad * 180 / M_PI);
  const std_msgs::Header header = tableHeader();
  result->steps = pose_->episode().steps();
  result->pose.header = header;
  result->pose.pose = toPoseMsg(e->refined.pose);
  result->pose_with_covariance.header = header;
  result->pose_with_covariance.pose.pose = result->pose.pose;
  std::copy(e->covariance.begin(), e->covariance.end(),
            result->pose_with_covariance.pose.covariance.begin());
  result->confidence = e->confidence;
  result->icp_rms_mm = 1e3 * e->refined.fit.rms_m;
  result->target_points = static_cast<uint32_t>(target_points_.size());
  result->cells = toObjectCells(e->discrete, e->voxels);

  visualization_msgs::MarkerArray markers;
  markers.markers.push_back(
      voxelWireMarker(e->voxels, g, header, "estimated_object", 4, {1.0f, 0.55f, 0.0f, 1.0f}));
  char legend[160];
  std::snprintf(legend, sizeof legend,
                "estimate (orange wire): %s at (%d, %d), orientation %d, confidence %.2f",
                e->discrete.object.c_str(), e->discrete.anchor.x, e->discrete.anchor.y,
                e->discrete.orientation, result->confidence);
  markers.markers.push_back(legendMarker(g, header, "estimate_legend", 5, 2, legend));
  markers_pub_.publish(markers);
  cells_pub_.publish(toEstimateCells(e->discrete, e->voxels, e->refined.pose, header));
  covariance_pub_.publish(result->pose_with_covariance);
  estimate_pub_.publish(result->pose);
  ROS_INFO("pose_estimation_node: episode %u step %d: %s at (%d, %d) orientation %d, confidence "
           "%.3f (top share %.3f, ICP rms %.2f mm over %d points, %.0f %% inliers)",
           episodeNumber(), result->steps, e->discrete.object.c_str(), e->discrete.anchor.x,
           e->discrete.anchor.y, e->discrete.orientation, result->confidence, e->top_share,
           result->icp_rms_mm, e->refined.fit.points, 100.0 * e->refined.fit.inlier_fraction);
  return true;
}

void PoseEstimationNode::publishInterim() {
  active_pose_estimation::EstimatePoseResult interim;
  publishEstimate(&interim);
}

void PoseEstimationNode::finishEpisode() {
  active_pose_estimation::EstimatePoseResult result;
  const ape::pomcp::StopReason stop = stopReason();
  result.stop = ape::pomcp::toString(stop);
  result.message = stopMessage().empty() ? result.stop : stopMessage();
  if (publishEstimate(&result)) {
    ROS_INFO("pose_estimation_node: episode %u: %s after %d steps; pose/estimate published",
             episodeNumber(), result.stop.c_str(), result.steps);
  } else if (pose_) {
    result.steps = pose_->episode().steps();
    ROS_ERROR("pose_estimation_node: episode %u: the belief is empty; no estimate",
              episodeNumber());
  }
  answerGoal(server_, result);
}

}  // namespace ape_nodes
