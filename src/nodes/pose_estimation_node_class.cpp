#include "active_pose_estimation/nodes/pose_estimation_node.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <geometry_msgs/PoseStamped.h>
#include <std_msgs/String.h>
#include <visualization_msgs/MarkerArray.h>

#include "active_pose_estimation/GroundTruth.h"
#include "active_pose_estimation/Move.h"
#include "active_pose_estimation/nodes/belief_conversions.h"
#include "active_pose_estimation/nodes/node_params.h"
#include "active_pose_estimation/pose/pose_episode.h"
#include "active_pose_estimation/search/search_options.h"

namespace ape_nodes {

// ------------------------------------------------------------------------------ options

PoseNodeOptions PoseNodeOptions::load(const ros::NodeHandle& nh) {
  PoseNodeOptions o;
  o.loadShared(nh);
  readParam(nh, "icp_max_iterations", &o.icp_max_iterations);
  readParam(nh, "icp_max_correspondence_m", &o.icp_max_correspondence_m);
  readParam(nh, "icp_max_correction_m", &o.icp_max_correction_m);
  o.validate();
  return o;
}

void PoseNodeOptions::validate() const {
  validateShared();
  auto fail = [](const std::string& name, const std::string& why) {
    throw std::invalid_argument("~" + name + ": " + why);
  };
  if (icp_max_iterations < 1) fail("icp_max_iterations", "must be >= 1");
  if (!(icp_max_correspondence_m > 0.0) || !std::isfinite(icp_max_correspondence_m))
    fail("icp_max_correspondence_m", "must be > 0");
  if (!(icp_max_correction_m > 0.0) || !std::isfinite(icp_max_correction_m))
    fail("icp_max_correction_m", "must be > 0");
}

// ------------------------------------------------------------------------------ node

PoseEstimationNode::PoseEstimationNode(ros::NodeHandle nh, ros::NodeHandle private_nh)
    : options_(PoseNodeOptions::load(private_nh)),
      nh_(nh),
      private_nh_(private_nh),
      tf_listener_(tf_buffer_) {
  library_ = ape::ObjectLibrary::loadFile(options_.objects_path);
  pose_options_ = ape::poseOptionsFrom(ape::loadSearchOptionsFile(options_.search_config));
  pose_options_.placement = ape::placementSetFromString(options_.placement);
  options_.applyTo(&pose_options_.planner, &pose_options_.max_steps);
  pose_options_.validate();
  perception_options_ = ape::perception::loadPerceptionOptionsFile(options_.perception_config);

  estimate_pub_ = nh_.advertise<geometry_msgs::PoseStamped>("pose/estimate", 1, true);
  cells_pub_ = nh_.advertise<active_pose_estimation::GroundTruth>("pose/estimate_cells", 1, true);
  markers_pub_ = private_nh_.advertise<visualization_msgs::MarkerArray>("markers", 1, true);
  status_pub_ = private_nh_.advertise<std_msgs::String>("status", 10, true);
  mover_ = MoveCaller(nh_, options_.move_service, "pose_estimation_node");
  belief_sub_ = nh_.subscribe("search/belief", 1, &PoseEstimationNode::onBelief, this);
  info_sub_ = nh_.subscribe("camera/rgb/camera_info", 1, &PoseEstimationNode::onCameraInfo, this);
  cloud_sub_ = nh_.subscribe("camera/depth/points", 2, &PoseEstimationNode::onCloud, this);
  ROS_INFO("pose_estimation_node: waiting for search/belief (placement %s, N_sim %d, K %d, "
           "seed %d, budget %d)",
           options_.placement.c_str(), options_.n_sim, options_.particles, options_.seed,
           pose_options_.max_steps);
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
    const ape::GridSpec& g = pose_options_.grid;
    if (h.grid.width != g.width || h.grid.height != g.height || h.grid.levels != g.levels ||
        std::abs(h.grid.cell_size_m - g.cell_size_m) > 1e-9)
      throw std::invalid_argument("BeliefArray: grid differs from ~search_config's grid");
    handoff_ = std::move(h);
    have_handoff_ = true;
    ROS_INFO("pose_estimation_node: belief of '%s' with %zu particles received",
             handoff_.object.c_str(), handoff_.particles.size());
  } catch (const std::exception& e) {
    ROS_ERROR("pose_estimation_node: search/belief rejected: %s", e.what());
  }
}

void PoseEstimationNode::onCameraInfo(const sensor_msgs::CameraInfoConstPtr& info) {
  try {
    intrinsics_ = intrinsicsFromCameraInfo(*info);
    have_intrinsics_ = true;
  } catch (const std::exception& e) {
    ROS_ERROR_THROTTLE(5.0, "pose_estimation_node: camera_info rejected: %s", e.what());
  }
}

bool PoseEstimationNode::start(ape::Cell2 cell) {
  try {
    const ape::GridSpec& g = pose_options_.grid;
    poses_ = std::make_unique<ape::PoseSpace3D>(library_.get(handoff_.object),
                                                pose_options_.placement, g,
                                                std::vector<ape::Cell2>{});
    model_ = std::make_unique<ape::PoseModel>(pose_options_, poses_.get(), cell, handoff_.map);
    planner_ = std::make_unique<ape::pomcp::Planner<ape::PoseModel>>(model_.get(), pose_options_.planner);
    model_->setPrior(ape::footprintLogPrior(handoff_, *poses_, pose_options_.error));
    planner_->setBelief(ape::handOffBelief(handoff_, *poses_, g.index(cell)));
  } catch (const std::exception& e) {
    ROS_ERROR("pose_estimation_node: cannot start from the search's belief: %s", e.what());
    done_ = true;
    return false;
  }
  if (cell != handoff_.agent)
    ROS_WARN("pose_estimation_node: the camera is over (%d, %d), the search ended at (%d, %d)",
             cell.x, cell.y, handoff_.agent.x, handoff_.agent.y);
  ROS_INFO("pose_estimation_node: start over cell (%d, %d) with %zu 3D particles", cell.x,
           cell.y, planner_->belief().particles.size());
  return true;
}

void PoseEstimationNode::onCloud(const sensor_msgs::PointCloud2ConstPtr& cloud) {
  if (done_ || !have_handoff_) return;
  const ros::WallTime arrival = ros::WallTime::now();
  if (!have_intrinsics_) {
    ROS_WARN_THROTTLE(5.0, "pose_estimation_node: no camera_info yet, cloud skipped");
    return;
  }
  if (!mover_.isFresh(cloud->header.stamp)) return;  // an old view
  CloudArrays arrays;
  try {
    arrays = cloudArrays(*cloud);
  } catch (const std::exception& e) {
    ROS_ERROR_THROTTLE(5.0, "pose_estimation_node: cloud rejected: %s", e.what());
    return;
  }
  Eigen::Isometry3d camera_pose;
  ape::Cell2 cell;
  if (!cameraViewAt(tf_buffer_, options_.table_frame, cloud->header, options_.tf_timeout_s,
                    pose_options_.grid, "pose_estimation_node", &camera_pose, &cell))
    return;
  if (!mover_.showsExpectedCell(cell)) return;  // an old view, re-published
  if (mover_.hasPending()) {
    if (!mover_.call(mover_.pending()) && !mover_.hasPending()) done_ = true;
    return;
  }

  ape::PoseObservation obs;
  const ape::perception::CloudView view{arrays.points.data(), arrays.rgb.data(),
                                        arrays.points.size()};
  try {
    obs = ape::perception::voxelObservation(view, camera_pose, intrinsics_, pose_options_.grid,
                                            perception_options_);
  } catch (const std::exception& e) {
    ROS_ERROR_THROTTLE(5.0, "pose_estimation_node: perception failed, cloud skipped: %s",
                       e.what());
    return;
  }
  if (!model_ && !start(cell)) return;
  const auto points =
      ape::perception::targetPoints(view, camera_pose, perception_options_.colours);
  target_points_.insert(target_points_.end(), points.begin(), points.end());

  planner_->update(mover_.takeLastAction(), obs);
  const auto summary = model_->summarise(planner_->belief());
  if (summary.terminal || mover_.steps() >= pose_options_.max_steps) {
    publishProgress(summary, 0.0, 0.0);
    finish(summary);
    return;
  }
  const int action = planner_->plan();
  const double planning_ms = planner_->lastPlanStats().elapsed_ms;
  const double latency_ms = (ros::WallTime::now() - arrival).toSec() * 1e3 - planning_ms;
  latencies_ms_.push_back(latency_ms);
  ROS_DEBUG("pose_estimation_node: step %d latency %.3f ms (planning %.3f ms excluded)",
            mover_.steps() + 1, latency_ms, planning_ms);
  if (!mover_.call(action)) {
    if (!mover_.hasPending()) finish(summary);
    return;
  }
  publishProgress(summary, planning_ms, latency_ms);
}

void PoseEstimationNode::publishProgress(const ape::PoseModel::BeliefSummary& summary,
                                         double planning_ms, double latency_ms) {
  const ape::GridSpec& g = pose_options_.grid;
  std_msgs::Header header;
  header.frame_id = options_.table_frame;
  header.stamp = ros::Time::now();
  const auto& belief = planner_->belief();
  std::vector<double> voxel_weight(g.numVoxels(), 0.0);
  for (size_t i = 0; i < belief.particles.size(); ++i)
    for (int v : (*poses_)[belief.particles[i].hypothesis].voxel_list)
      if (v >= 0 && v < g.numVoxels()) voxel_weight[v] += belief.weights[i];
  std::vector<ape::Cell3> seen_object;
  const ape::Grid3D& map = model_->map();
  for (int i = 0; i < map.size(); ++i)
    if (map[i] == ape::CellValue::kObject) seen_object.push_back(g.cell3(i));
  const ape::Cell2 c = model_->agentCell();
  visualization_msgs::MarkerArray markers;
  markers.markers.push_back(mapMarker(map.level(0), g, header, "pose_map_level0", 0));
  markers.markers.push_back(voxelDensityMarker(voxel_weight, g, header, 1));
  markers.markers.push_back(
      voxelMarker(seen_object, g, header, "seen_object_voxels", 2, {0.95f, 0.1f, 0.1f, 0.35f}));
  const auto fp = ape::visibleCells(g, ape::cameraPoseOverCell(g, c, pose_options_.camera.height_m),
                                    pose_options_.camera.intrinsics);
  markers.markers.push_back(footprintMarker(fp, g, header, 3));
  markers_pub_.publish(markers);

  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(3);
  s << "phase=pose step=" << mover_.steps() << " cell=(" << c.x << "," << c.y
    << ") particles=" << belief.particles.size() << " entropy_bits=" << summary.entropy_bits
    << " top_share=" << summary.top_share << " voxel_sets=" << summary.distinct_voxel_sets
    << " planning_ms=" << planning_ms << " latency_ms=" << latency_ms
    << (summary.terminal ? " terminal=1" : "");
  std_msgs::String status;
  status.data = s.str();
  status_pub_.publish(status);
  ROS_INFO_STREAM("pose_estimation_node: " << status.data);
}

void PoseEstimationNode::finish(const ape::PoseModel::BeliefSummary& summary) {
  done_ = true;
  if (summary.top_hypothesis < 0) {
    ROS_ERROR("pose_estimation_node: the belief is empty; no estimate");
    return;
  }
  const ape::GridSpec& g = pose_options_.grid;
  const ape::PlacedObject estimate = (*poses_)[summary.top_hypothesis].pose;
  std::vector<ape::Cell3> voxels = estimate.voxels(library_);
  std::sort(voxels.begin(), voxels.end());
  const Eigen::Isometry3d discrete = ape::perception::objectPose(estimate, library_, g.cell_size_m);
  Eigen::Isometry3d refined = discrete;
  ape::perception::IcpResult icp;
  if (!target_points_.empty()) {
    try {
      icp = ape::perception::refineByIcp(target_points_,
                                         ape::perception::modelCloud(voxels, g.cell_size_m),
                                         options_.icp_max_iterations,
                                         options_.icp_max_correspondence_m);
      const double shift = icp.correction.translation().norm();
      if (icp.converged && shift <= options_.icp_max_correction_m)
        refined = icp.correction * discrete;
      else
        ROS_WARN("pose_estimation_node: ICP correction discarded (converged %d, %.4f m)",
                 icp.converged ? 1 : 0, shift);
    } catch (const std::exception& e) {
      ROS_WARN("pose_estimation_node: ICP failed, the discrete pose is kept: %s", e.what());
    }
  }
  std_msgs::Header header;
  header.frame_id = options_.table_frame;
  header.stamp = ros::Time::now();
  geometry_msgs::PoseStamped pose;
  pose.header = header;
  pose.pose = toPoseMsg(refined);

  visualization_msgs::MarkerArray markers;
  markers.markers.push_back(
      voxelMarker(voxels, g, header, "estimated_object", 4, {1.0f, 0.55f, 0.0f, 0.8f}));
  markers_pub_.publish(markers);

  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(4);
  s << "phase=pose_done steps=" << mover_.steps() << " terminal=" << (summary.terminal ? 1 : 0)
    << " object=" << estimate.object << " anchor=(" << estimate.anchor.x << ","
    << estimate.anchor.y << ") orientation=" << estimate.orientation
    << " position=(" << refined.translation().x() << "," << refined.translation().y() << ","
    << refined.translation().z() << ") icp_fitness=" << icp.fitness
    << " target_points=" << target_points_.size()
    << " latency_median_ms=" << median(latencies_ms_);
  std_msgs::String status;
  status.data = s.str();
  status_pub_.publish(status);
  // The estimate last: an observer that stops on it has seen the final status.
  cells_pub_.publish(toEstimateCells(estimate, voxels, refined, header));
  estimate_pub_.publish(pose);
  ROS_INFO_STREAM("pose_estimation_node: " << status.data << "; pose/estimate published");
}

}  // namespace ape_nodes
