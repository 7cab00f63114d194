#include "active_pose_estimation/nodes/search_node.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <std_msgs/String.h>
#include <visualization_msgs/MarkerArray.h>

#include "active_pose_estimation/BeliefArray.h"
#include "active_pose_estimation/Move.h"
#include "active_pose_estimation/nodes/belief_conversions.h"
#include "active_pose_estimation/nodes/node_params.h"
#include "active_pose_estimation/pose/hand_off.h"

namespace ape_nodes {

// ------------------------------------------------------------------------------ options

SearchNodeOptions SearchNodeOptions::load(const ros::NodeHandle& nh) {
  SearchNodeOptions o;
  o.loadShared(nh);
  readParam(nh, "object", &o.object);
  readParam(nh, "observation", &o.observation);
  readParam(nh, "min_step_period_s", &o.min_step_period_s);
  o.validate();
  return o;
}

void SearchNodeOptions::validate() const {
  validateShared();
  auto fail = [](const std::string& name, const std::string& why) {
    throw std::invalid_argument("~" + name + ": " + why);
  };
  if (object.empty()) fail("object", "must be set: the name of the target in ~objects");
  if (observation != "grid" && observation != "binary")
    fail("observation", "'" + observation + "' is not grid or binary");
  if (!(min_step_period_s >= 0.0) || !std::isfinite(min_step_period_s))
    fail("min_step_period_s", "must be >= 0");
}

// ------------------------------------------------------------------------------ node

SearchNode::SearchNode(ros::NodeHandle nh, ros::NodeHandle private_nh)
    : options_(SearchNodeOptions::load(private_nh)),
      nh_(nh),
      private_nh_(private_nh),
      tf_listener_(tf_buffer_),
      it_(nh) {
  library_ = ape::ObjectLibrary::loadFile(options_.objects_path);
  if (!library_.contains(options_.object))
    throw std::invalid_argument("~object: '" + options_.object + "' is not in " +
                                options_.objects_path);
  search_options_ = ape::loadSearchOptionsFile(options_.search_config);
  search_options_.observation = ape::observationKindFromString(options_.observation);
  search_options_.placement = ape::placementSetFromString(options_.placement);
  options_.applyTo(&search_options_.planner, &search_options_.max_steps);
  search_options_.validate();
  max_steps_ = search_options_.max_steps;
  perception_options_ = ape::perception::loadPerceptionOptionsFile(options_.perception_config);
  poses_ = std::make_unique<ape::PoseSpace>(library_.get(options_.object),
                                            search_options_.placement, search_options_.grid,
                                            std::vector<ape::Cell2>{});

  belief_pub_ = nh_.advertise<active_pose_estimation::BeliefArray>("search/belief", 1, true);
  markers_pub_ = private_nh_.advertise<visualization_msgs::MarkerArray>("markers", 1, true);
  status_pub_ = private_nh_.advertise<std_msgs::String>("status", 10, true);
  mover_ = MoveCaller(nh_, options_.move_service, "search_node");
  info_sub_ = nh_.subscribe("camera/rgb/camera_info", 1, &SearchNode::onCameraInfo, this);
  // A queue of 2: the fresh view and one re-publication may arrive during a move call.
  image_sub_ = it_.subscribe("camera/rgb/image_raw", 2, &SearchNode::onImage, this);
  ROS_INFO("search_node: looking for '%s' (%s observations, N_sim %d, K %d, seed %d, budget %d)",
           options_.object.c_str(), options_.observation.c_str(), options_.n_sim,
           options_.particles, options_.seed, max_steps_);
}

void SearchNode::onCameraInfo(const sensor_msgs::CameraInfoConstPtr& info) {
  try {
    intrinsics_ = intrinsicsFromCameraInfo(*info);
    have_intrinsics_ = true;
  } catch (const std::exception& e) {
    ROS_ERROR_THROTTLE(5.0, "search_node: camera_info rejected: %s", e.what());
  }
}

void SearchNode::onImage(const sensor_msgs::ImageConstPtr& image) {
  if (done_) return;
  const ros::WallTime arrival = ros::WallTime::now();
  if (!have_intrinsics_) {
    ROS_WARN_THROTTLE(5.0, "search_node: no camera_info yet, image skipped");
    return;
  }
  if (!mover_.isFresh(image->header.stamp)) {
    ROS_DEBUG("search_node: image stamped before the last move request, skipped");
    return;
  }
  std::vector<uint8_t> rgb;
  try {
    rgb = packedRgb(*image);
  } catch (const std::exception& e) {
    ROS_ERROR_THROTTLE(5.0, "search_node: image rejected: %s", e.what());
    return;
  }
  Eigen::Isometry3d camera_pose;
  ape::Cell2 cell;
  if (!cameraViewAt(tf_buffer_, options_.table_frame, image->header, options_.tf_timeout_s,
                    search_options_.grid, "search_node", &camera_pose, &cell))
    return;
  if (!mover_.showsExpectedCell(cell)) {
    ROS_DEBUG("search_node: image of cell (%d, %d), waiting for (%d, %d)", cell.x, cell.y,
              mover_.expectedCell().x, mover_.expectedCell().y);
    return;
  }
  if (mover_.hasPending()) {  // the last move call failed: retry before observing again
    if (!callMove(mover_.pending()) && !mover_.hasPending()) done_ = true;
    return;
  }

  ape::SearchObservation obs;
  try {
    obs = ape::perception::gridObservation(
        ape::perception::RgbImageView{static_cast<int>(image->width),
                                      static_cast<int>(image->height), rgb.data()},
        camera_pose, intrinsics_, search_options_.grid, perception_options_,
        search_options_.observation);
  } catch (const std::exception& e) {
    ROS_ERROR_THROTTLE(5.0, "search_node: perception failed, image skipped: %s", e.what());
    return;
  }

  if (!model_) {
    model_ = std::make_unique<ape::SearchModel>(search_options_, poses_.get(), cell);
    planner_ = std::make_unique<ape::SearchPlanner>(model_.get(), search_options_.planner);
    planner_->initialiseBelief();
    ROS_INFO("search_node: start over cell (%d, %d)", cell.x, cell.y);
  }
  planner_->update(mover_.takeLastAction(), obs);
  const auto summary = model_->summarise(planner_->belief());
  if (summary.terminal || mover_.steps() >= max_steps_) {
    publishProgress(summary, 0.0, 0.0);
    finish(summary);
    return;
  }
  const int action = planner_->plan();
  const double planning_ms = planner_->lastPlanStats().elapsed_ms;
  const double latency_ms = (ros::WallTime::now() - arrival).toSec() * 1e3 - planning_ms;
  latencies_ms_.push_back(latency_ms);
  ROS_DEBUG("search_node: step %d latency %.3f ms (planning %.3f ms excluded)", mover_.steps() + 1,
            latency_ms, planning_ms);
  if (options_.min_step_period_s > 0.0) {
    const double wait_s = options_.min_step_period_s - (ros::WallTime::now() - last_move_).toSec();
    if (wait_s > 0.0) ros::WallDuration(wait_s).sleep();
  }
  if (!callMove(action)) {
    if (!mover_.hasPending()) finish(summary);  // refused: stop with the belief as it is
    return;
  }
  publishProgress(summary, planning_ms, latency_ms);
}

bool SearchNode::callMove(int action) {
  if (!mover_.call(action)) return false;
  last_move_ = ros::WallTime::now();
  const ape::Cell2 predicted = ape::moveCell(model_->agentCell(), action);
  if (predicted != mover_.expectedCell())
    ROS_WARN("search_node: moved %s to (%d, %d), the model expected (%d, %d)",
             ape::actionName(action), mover_.expectedCell().x, mover_.expectedCell().y,
             predicted.x, predicted.y);
  return true;
}

void SearchNode::publishProgress(const ape::SearchModel::BeliefSummary& summary,
                                 double planning_ms, double latency_ms) {
  const ape::GridSpec& grid = search_options_.grid;
  std_msgs::Header header;
  header.frame_id = options_.table_frame;
  header.stamp = ros::Time::now();

  std::vector<double> cell_weight(grid.numCells(), 0.0);
  const auto& belief = planner_->belief();
  for (size_t i = 0; i < belief.particles.size(); ++i) {
    const double w = belief.weights[i];
    (*poses_)[belief.particles[i].hypothesis].footprint.forEach([&](int c) {
      if (c < grid.numCells()) cell_weight[c] += w;
    });
  }
  visualization_msgs::MarkerArray markers;
  markers.markers.push_back(mapMarker(model_->map(), grid, header, "search_map", 0));
  markers.markers.push_back(densityMarker(cell_weight, grid, header, 1));
  markers.markers.push_back(
      footprintMarker(model_->footprintCells(model_->agentIndex()), grid, header, 2));
  markers_pub_.publish(markers);

  const ape::Cell2 c = model_->agentCell();
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(3);
  s << "phase=search step=" << mover_.steps() << " cell=(" << c.x << "," << c.y
    << ") particles=" << belief.particles.size() << " entropy_bits=" << summary.entropy_bits
    << " top_share=" << summary.top_share << " planning_ms=" << planning_ms
    << " latency_ms=" << latency_ms << (summary.terminal ? " terminal=1" : "");
  std_msgs::String status;
  status.data = s.str();
  status_pub_.publish(status);
  ROS_INFO_STREAM("search_node: " << status.data);
}

void SearchNode::finish(const ape::SearchModel::BeliefSummary& summary) {
  done_ = true;
  std_msgs::Header header;
  header.frame_id = options_.table_frame;
  header.stamp = ros::Time::now();
  belief_pub_.publish(toBeliefArray(ape::makeHandOff(*model_, planner_->belief()), header));
  std::ostringstream fp;
  for (const ape::Cell2& c : ape::maskCells(summary.top_footprint, search_options_.grid))
    fp << " (" << c.x << "," << c.y << ")";
  ROS_INFO("search_node: %s after %d steps, top footprint share %.3f:%s; latency median %.3f ms "
           "over %zu steps; search/belief published",
           summary.terminal ? "terminal" : "budget spent", mover_.steps(), summary.top_share,
           fp.str().c_str(), median(latencies_ms_), latencies_ms_.size());
  std_msgs::String status;
  status.data = std::string("phase=search_done steps=") + std::to_string(mover_.steps()) +
                " terminal=" + (summary.terminal ? "1" : "0") +
                " latency_median_ms=" + std::to_string(median(latencies_ms_));
  status_pub_.publish(status);
}

}  // namespace ape_nodes
