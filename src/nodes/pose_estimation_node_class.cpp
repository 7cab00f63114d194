#include "active_pose_estimation/nodes/pose_estimation_node.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <geometry_msgs/PoseStamped.h>
#include <visualization_msgs/MarkerArray.h>

#include "active_pose_estimation/GroundTruth.h"
#include "active_pose_estimation/nodes/belief_conversions.h"
#include "active_pose_estimation/perception/perception.h"

namespace ape_nodes {

PoseEstimationNode::PoseEstimationNode(ros::NodeHandle nh, ros::NodeHandle private_nh)
    : EstimatorNode(nh, private_nh, "pose_estimation_node", Phase::kPose, {}) {
  estimate_pub_ = nh_.advertise<geometry_msgs::PoseStamped>("pose/estimate", 1, true);
  cells_pub_ = nh_.advertise<active_pose_estimation::GroundTruth>("pose/estimate_cells", 1, true);
  markers_pub_ = private_nh_.advertise<visualization_msgs::MarkerArray>("markers", 1, true);
  belief_sub_ = nh_.subscribe("search/belief", 1, &PoseEstimationNode::onBelief, this);
  cloud_sub_ = nh_.subscribe("camera/depth/points", 2, &PoseEstimationNode::onCloud, this);
  const auto& p = config_.pose;
  ROS_INFO(
      "pose_estimation_node: waiting for search/belief (placement %s, N_sim %d, K %d, "
      "seed %llu, budget %d)",
      ape::toString(p.placement), p.planner.num_simulations, p.planner.num_particles,
      static_cast<unsigned long long>(plannerSeed(p.planner)), p.max_steps);
}

void PoseEstimationNode::onBelief(const active_pose_estimation::BeliefArrayConstPtr& msg) {
  if (have_handoff_) {
    ROS_WARN("pose_estimation_node: a second search/belief ignored (one episode per run)");
    return;
  }
  try {
    ape::BeliefHandOff h = fromBeliefArray(*msg);
    if (!library_.contains(h.object))
      throw std::invalid_argument("BeliefArray: object '" + h.object + "' is not in " +
                                  options_.objects_path);
    const ape::GridSpec& g = config_.grid();
    if (h.grid.width != g.width || h.grid.height != g.height || h.grid.levels != g.levels ||
        std::abs(h.grid.cell_size_m - g.cell_size_m) > 1e-9)
      throw std::invalid_argument("BeliefArray: grid differs from the configuration's grid");
    handoff_ = std::move(h);
    have_handoff_ = true;
    ROS_INFO("pose_estimation_node: belief of '%s' with %zu particles received",
             handoff_.object.c_str(), handoff_.particles.size());
  } catch (const std::exception& e) {
    ROS_ERROR("pose_estimation_node: search/belief rejected: %s", e.what());
  }
}

bool PoseEstimationNode::start(ape::Cell2 cell) {
  try {
    pose_ = std::make_unique<ape::PoseEpisode>(config_.pose, library_.get(handoff_.object), cell,
                                               std::vector<ape::Cell2>{},
                                               plannerSeed(config_.pose.planner), &handoff_);
  } catch (const std::exception& e) {
    ROS_ERROR("pose_estimation_node: cannot start from the search's belief: %s", e.what());
    done_ = true;
    return false;
  }
  if (cell != handoff_.agent)
    ROS_WARN("pose_estimation_node: the camera is over (%d, %d), the search ended at (%d, %d)",
             cell.x, cell.y, handoff_.agent.x, handoff_.agent.y);
  ROS_INFO("pose_estimation_node: start over cell (%d, %d) with %zu 3D particles", cell.x, cell.y,
           pose_->episode().planner().belief().particles.size());
  return true;
}

void PoseEstimationNode::onCloud(const sensor_msgs::PointCloud2ConstPtr& cloud) {
  if (done_ || !have_handoff_) return;
  View view;
  if (!admit(cloud->header, &view)) return;
  CloudArrays arrays;
  ape::PoseObservation obs;
  ape::perception::CloudView cv;
  try {
    arrays = cloudArrays(*cloud);
    cv = ape::perception::CloudView{arrays.points.data(), arrays.rgb.data(), arrays.points.size()};
    obs = ape::perception::voxelObservation(cv, view.camera_pose, intrinsics_, config_.grid(),
                                            config_.perception);
  } catch (const std::exception& e) {
    ROS_ERROR_THROTTLE(5.0, "pose_estimation_node: cloud rejected: %s", e.what());
    return;
  }
  if (!pose_) {
    std::string why;
    if (!adoptCamera(view, &why)) {
      ROS_ERROR_THROTTLE(5.0, "pose_estimation_node: %s", why.c_str());
      return;
    }
    if (!start(view.cell)) return;
  }
  const auto points =
      ape::perception::targetPoints(cv, view.camera_pose, config_.perception.colours);
  target_points_.insert(target_points_.end(), points.begin(), points.end());
  proceed(pose_->episode(), pose_->observe(obs, view.cell), view);
}

void PoseEstimationNode::publishMarkers(const std_msgs::Header& header) {
  const ape::GridSpec& g = config_.grid();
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
  markers.markers.push_back(voxelDensityMarker(voxel_weight, g, header, 1));
  markers.markers.push_back(
      voxelMarker(seen_object, g, header, "seen_object_voxels", 2, {0.95f, 0.1f, 0.1f, 0.35f}));
  const auto fp = ape::visibleCells(g, ape::cameraPoseOverCell(g, c, config_.camera().height_m),
                                    config_.camera().intrinsics);
  markers.markers.push_back(footprintMarker(fp, g, header, 3));
  markers_pub_.publish(markers);
}

void PoseEstimationNode::finish() {
  done_ = true;
  if (!pose_ || pose_->episode().summary().top_hypothesis < 0) {
    ROS_ERROR("pose_estimation_node: the belief is empty; no estimate");
    return;
  }
  const auto& e = pose_->episode();
  const ape::GridSpec& g = config_.grid();
  const ape::PlacedObject estimate = pose_->estimatedPose();
  const std::vector<ape::Cell3> voxels = pose_->estimatedVoxels(library_);
  ape::perception::RefinedPose refined;
  refined.discrete = refined.pose = ape::perception::objectPose(estimate, library_, g.cell_size_m);
  if (!target_points_.empty()) {
    try {
      refined = ape::perception::refineEstimate(estimate, library_, g.cell_size_m, target_points_,
                                                config_.perception.icp);
      if (!refined.corrected)
        ROS_WARN("pose_estimation_node: ICP correction discarded (converged %d, %.4f m, %.2f deg)",
                 refined.icp.converged ? 1 : 0, refined.shift_m, refined.rotation_rad * 180 / M_PI);
    } catch (const std::exception& ex) {
      ROS_WARN("pose_estimation_node: ICP failed, the discrete pose is kept: %s", ex.what());
    }
  }
  const std_msgs::Header header = tableHeader();
  geometry_msgs::PoseStamped pose;
  pose.header = header;
  pose.pose = toPoseMsg(refined.pose);

  visualization_msgs::MarkerArray markers;
  markers.markers.push_back(
      voxelMarker(voxels, g, header, "estimated_object", 4, {1.0f, 0.55f, 0.0f, 0.8f}));
  markers_pub_.publish(markers);

  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(4);
  s << "phase=pose_done steps=" << e.steps()
    << " terminal=" << (e.stopReason() == ape::pomcp::StopReason::kTerminal ? 1 : 0)
    << " stop=" << ape::pomcp::toString(e.stopReason()) << " object=" << estimate.object
    << " anchor=(" << estimate.anchor.x << "," << estimate.anchor.y
    << ") orientation=" << estimate.orientation << " position=(" << refined.pose.translation().x()
    << "," << refined.pose.translation().y() << "," << refined.pose.translation().z()
    << ") icp_rms_mm=" << 1e3 * std::sqrt(std::max(0.0, refined.icp.fitness))
    << " target_points=" << target_points_.size() << " latency_median_ms=" << medianLatencyMs();
  publishStatus(s.str());
  // The estimate last: an observer that stops on it has seen the final status.
  cells_pub_.publish(toEstimateCells(estimate, voxels, refined.pose, header));
  estimate_pub_.publish(pose);
  ROS_INFO("pose_estimation_node: pose/estimate published");
}

}  // namespace ape_nodes
