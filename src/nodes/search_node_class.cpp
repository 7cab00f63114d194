#include "active_pose_estimation/nodes/search_node.h"

#include <sstream>
#include <stdexcept>

#include <visualization_msgs/MarkerArray.h>

#include "active_pose_estimation/BeliefArray.h"
#include "active_pose_estimation/nodes/belief_message.h"
#include "active_pose_estimation/nodes/markers.h"
#include "active_pose_estimation/nodes/node_params.h"
#include "active_pose_estimation/nodes/sensor_decoding.h"
#include "active_pose_estimation/perception/perception.h"
#include "active_pose_estimation/pose/hand_off.h"

namespace ape_nodes {

SearchNode::SearchNode(ros::NodeHandle nh, ros::NodeHandle private_nh)
    : EstimatorNode(nh, private_nh, "search_node", Phase::kSearch, {}),
      it_(nh),
      server_(private_nh, "search", false) {
  if (config_.search.policy == ape::SearchPolicy::kOracle)
    throw std::invalid_argument(
        "~policy / search.policy: oracle walks to the target's true pose, which the estimators "
        "never see (it is ape_experiment's baseline); use pomcp, sweep or greedy");
  belief_pub_ = nh_.advertise<active_pose_estimation::BeliefArray>("search/belief", 1, true);
  markers_pub_ = private_nh_.advertise<visualization_msgs::MarkerArray>("markers", 1, true);
  // A queue of 2: the fresh view and one re-publication may arrive during a move call.
  image_sub_ = it_.subscribe("camera/rgb/image_raw", 2, &SearchNode::onImage, this);
  server_.registerGoalCallback([this] { onGoal(); });
  server_.registerPreemptCallback([this] { onPreempt(); });
  server_.start();
  const auto& s = config_.search;
  ROS_INFO("search_node: ready for goals on %s (%s observations, %s policy, N_sim %d, K %d, "
           "budget %d)",
           private_nh_.resolveName("search").c_str(), ape::toString(s.observation),
           ape::toString(s.policy), s.planner.num_simulations, s.planner.num_particles,
           s.max_steps);
}

void SearchNode::onGoal() {
  const auto goal = server_.acceptNewGoal();
  if (!goal) return;  // cancelled before it was accepted
  search_.reset();
  object_ = goal->object;
  ape::ConfigOverrides goal_overrides;
  if (!goal->observation.empty()) goal_overrides.observation = goal->observation;
  std::string refused;
  if (!library_.contains(object_)) {
    refused = "goal.object: '" + object_ + "' is not in " + options_.objects_path;
  } else if (goal->max_steps < 0) {
    refused = "goal.max_steps: must be >= 0 (0: the configuration's budget)";
  } else {
    try {
      ape::Configuration trial = config_;
      goal_overrides.applyTo(&trial, "goal.");
    } catch (const std::exception& e) {
      refused = e.what();
    }
  }
  if (!refused.empty()) {
    ROS_ERROR("search_node: goal refused: %s", refused.c_str());
    active_pose_estimation::SearchObjectResult result;
    result.stop = "error";
    result.message = refused;
    server_.setAborted(result, refused);
    return;
  }
  clearMarkers();
  beginEpisode(goal->seed, goal->max_steps);
  goal_overrides.applyTo(&config_, "goal.");
  ROS_INFO("search_node: looking for '%s' (%s observations)", object_.c_str(),
           ape::toString(config_.search.observation));
}

void SearchNode::onPreempt() { preemptEpisode(server_, search_); }

void SearchNode::onImage(const sensor_msgs::ImageConstPtr& image) {
  handleView(
      search_, image->header, viewHash(image->data),
      [&](const View& view) {
        return std::make_unique<ape::SearchEpisode>(config_.shared, config_.search,
                                                    library_.get(object_), view.cell,
                                                    std::vector<ape::Cell2>{}, episode_seed_,
                                                    activeEpisode());
      },
      [&](const View& view, ape::SearchObservation* obs) {
        try {
          const std::vector<uint8_t> rgb = packedRgb(*image);
          *obs = ape::perception::gridObservation(
              ape::perception::RgbImageView{static_cast<int>(image->width),
                                            static_cast<int>(image->height), rgb.data()},
              view.camera_pose, config_.shared.camera.intrinsics, config_.shared,
              config_.perception, config_.search.observation);
          return true;
        } catch (const std::exception& e) {
          skip(std::string("images rejected: ") + e.what());
          ROS_ERROR_THROTTLE(5.0, "search_node: image rejected: %s", e.what());
          return false;
        }
      });
}

void SearchNode::publishMarkers(const std_msgs::Header& header) {
  if (!search_) return;
  const ape::GridSpec& grid = config_.shared.grid;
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
  for (auto& m : densityMarkers(cell_weight, grid, header, 1)) markers.markers.push_back(m);
  markers.markers.push_back(
      footprintMarker(model.footprintCells(model.agentIndex()), grid, header, 2));
  markers_pub_.publish(markers);
}

void SearchNode::clearMarkers() { markers_pub_.publish(deleteAllMarkers()); }

void SearchNode::publishFeedback(const active_pose_estimation::EpisodeProgress& progress) {
  if (!server_.isActive()) return;
  active_pose_estimation::SearchObjectFeedback f;
  f.progress = progress;
  server_.publishFeedback(f);
}

void SearchNode::finishEpisode() {
  active_pose_estimation::SearchObjectResult result;
  const ape::pomcp::StopReason stop = stopReason();
  result.stop = ape::pomcp::toString(stop);
  result.message = stopMessage().empty() ? result.stop : stopMessage();
  if (search_) {
    const auto& e = search_->episode();
    result.steps = e.steps();
    result.top_share = e.summary().top_share;
    for (const ape::Cell2& c : search_->estimatedCells()) {
      result.cells_x.push_back(c.x);
      result.cells_y.push_back(c.y);
    }
    result.belief = toBeliefArray(ape::makeHandOff(*search_), tableHeader());
    belief_pub_.publish(result.belief);
    std::ostringstream fp;
    for (const ape::Cell2& c : search_->estimatedCells()) fp << " (" << c.x << "," << c.y << ")";
    ROS_INFO("search_node: episode %u: %s after %d steps, top footprint share %.3f:%s; latency "
             "median %.3f ms; search/belief published",
             episodeNumber(), ape::pomcp::toString(stop), e.steps(), result.top_share,
             fp.str().c_str(), medianLatencyMs());
  }
  answerGoal(server_, result);
}

}  // namespace ape_nodes
