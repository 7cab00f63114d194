#include "active_pose_estimation/nodes/search_node.h"

#include <sstream>
#include <stdexcept>

#include <visualization_msgs/MarkerArray.h>

#include "active_pose_estimation/BeliefArray.h"
#include "active_pose_estimation/nodes/belief_conversions.h"
#include "active_pose_estimation/nodes/node_params.h"
#include "active_pose_estimation/perception/perception.h"
#include "active_pose_estimation/pose/hand_off.h"

namespace ape_nodes {

SearchNode::SearchNode(ros::NodeHandle nh, ros::NodeHandle private_nh)
    : EstimatorNode(nh, private_nh, "search_node", Phase::kSearch, {"object"}), it_(nh) {
  readParam(private_nh, "object", &object_);
  if (object_.empty())
    throw std::invalid_argument("~object: must be set: the name of the target in ~objects");
  if (!library_.contains(object_))
    throw std::invalid_argument("~object: '" + object_ + "' is not in " + options_.objects_path);

  belief_pub_ = nh_.advertise<active_pose_estimation::BeliefArray>("search/belief", 1, true);
  markers_pub_ = private_nh_.advertise<visualization_msgs::MarkerArray>("markers", 1, true);
  // A queue of 2: the fresh view and one re-publication may arrive during a move call.
  image_sub_ = it_.subscribe("camera/rgb/image_raw", 2, &SearchNode::onImage, this);
  const auto& s = config_.search;
  ROS_INFO("search_node: looking for '%s' (%s observations, N_sim %d, K %d, seed %llu, budget %d)",
           object_.c_str(), ape::toString(s.observation), s.planner.num_simulations,
           s.planner.num_particles, static_cast<unsigned long long>(plannerSeed(s.planner)),
           s.max_steps);
}

void SearchNode::onImage(const sensor_msgs::ImageConstPtr& image) {
  if (done_) return;
  View view;
  if (!admit(image->header, &view)) return;
  std::vector<uint8_t> rgb;
  ape::SearchObservation obs;
  try {
    rgb = packedRgb(*image);
    obs = ape::perception::gridObservation(
        ape::perception::RgbImageView{static_cast<int>(image->width),
                                      static_cast<int>(image->height), rgb.data()},
        view.camera_pose, intrinsics_, config_.grid(), config_.perception,
        config_.search.observation);
  } catch (const std::exception& e) {
    ROS_ERROR_THROTTLE(5.0, "search_node: image rejected: %s", e.what());
    return;
  }
  if (!search_) {
    std::string why;
    if (!adoptCamera(view, &why)) {
      ROS_ERROR_THROTTLE(5.0, "search_node: %s", why.c_str());
      return;
    }
    search_ = std::make_unique<ape::SearchEpisode>(config_.search, library_.get(object_), view.cell,
                                                   std::vector<ape::Cell2>{},
                                                   plannerSeed(config_.search.planner));
    ROS_INFO("search_node: start over cell (%d, %d); camera %d x %d px, fx %.1f, %.3f m up",
             view.cell.x, view.cell.y, intrinsics_.width, intrinsics_.height, intrinsics_.fx,
             config_.camera().height_m);
  }

  proceed(search_->episode(), search_->observe(obs, view.cell), view);
}

void SearchNode::publishMarkers(const std_msgs::Header& header) {
  const ape::GridSpec& grid = config_.grid();
  const ape::SearchModel& model = search_->model();
  std::vector<double> cell_weight(grid.numCells(), 0.0);
  const auto& belief = search_->episode().planner().belief();
  for (size_t i = 0; i < belief.particles.size(); ++i) {
    const double w = belief.weights[i];
    search_->poses()[belief.particles[i].hypothesis].footprint.forEach([&](int c) {
      if (c < grid.numCells()) cell_weight[c] += w;
    });
  }
  visualization_msgs::MarkerArray markers;
  markers.markers.push_back(mapMarker(model.map(), grid, header, "search_map", 0));
  markers.markers.push_back(densityMarker(cell_weight, grid, header, 1));
  markers.markers.push_back(
      footprintMarker(model.footprintCells(model.agentIndex()), grid, header, 2));
  markers_pub_.publish(markers);
}

void SearchNode::finish() {
  done_ = true;
  if (!search_) return;
  const auto& e = search_->episode();
  belief_pub_.publish(toBeliefArray(ape::makeHandOff(*search_), tableHeader()));
  std::ostringstream fp;
  for (const ape::Cell2& c : search_->estimatedCells()) fp << " (" << c.x << "," << c.y << ")";
  ROS_INFO(
      "search_node: %s after %d steps, top footprint share %.3f:%s; latency median %.3f ms; "
      "search/belief published",
      ape::pomcp::toString(e.stopReason()), e.steps(), e.summary().top_share, fp.str().c_str(),
      medianLatencyMs());
  publishStatus(std::string("phase=search_done steps=") + std::to_string(e.steps()) +
                " terminal=" + (e.stopReason() == ape::pomcp::StopReason::kTerminal ? "1" : "0") +
                " latency_median_ms=" + std::to_string(medianLatencyMs()));
}

}  // namespace ape_nodes
