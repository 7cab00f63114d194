// What the two estimator nodes (search_node, pose_estimation_node) share: the configuration
// and its overrides, the camera's intrinsics, the gate a view must pass (fresh, TF at its
// stamp, over the grid, over the cell the last move answered), the step after an update
// (progress, pacing, the move and its retry) and the latency measurement. Each node adds
// what is its own: the view's conversion to an observation, its episode, its markers and
// its result.
//
// Parameters (private, read once, checked at start-up; a bad or unknown one stops the node
// with one message naming it). ROS wiring:
//   ~config (string, <pkg>/config/ape.yaml)    the configuration (config/configuration.h)
//   ~objects (string, <pkg>/config/objects.yaml)
//   ~move_service (string, "sim/move"), ~table_frame (string, "table")
//   ~tf_timeout_s (double > 0, 0.5)            wait for TF at a view's stamp
//   ~min_step_period_s (double >= 0, 0)        at least this long between moves (demos, rviz)
// Overrides of the configuration (each logged at start-up when set):
//   ~n_sim, ~particles (int >= 1)   both planners' N_sim and K
//   ~seed (int >= 0)                this phase's planner seed (else the configuration's)
//   ~max_steps (int >= 1)           this phase's step budget
//   ~placement (flat | upright | any)  this phase's pose hypotheses
//   ~observation (grid | binary)    search_node only
//
// Threading: all callbacks on the single ros::spin() thread (the move call blocks it, which
// queues the views of the new pose); the TF listener has its own thread.
#pragma once

#include <optional>
#include <set>
#include <string>
#include <vector>

#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <std_msgs/Header.h>
#include <std_msgs/String.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <Eigen/Geometry>

#include "active_pose_estimation/config/configuration.h"
#include "active_pose_estimation/core/object_library.h"
#include "active_pose_estimation/nodes/move_caller.h"
#include "active_pose_estimation/pomcp/episode.h"

namespace ape_nodes {

enum class Phase { kSearch, kPose };

struct EstimatorNodeOptions {
  std::string config_path;   ///< ~config; empty: <package>/config/ape.yaml
  std::string objects_path;  ///< ~objects; empty: <package>/config/objects.yaml
  std::string move_service = "sim/move";
  std::string table_frame = "table";
  double tf_timeout_s = 0.5;
  double min_step_period_s = 0.0;
  std::optional<int> seed;         ///< this phase's planner seed
  ape::ConfigOverrides overrides;  ///< ~n_sim, ~particles, ~max_steps, ~placement (, ~observation)

  /// Reads the private parameters; `phase` decides what ~max_steps and ~placement override;
  /// `own` are the node's further parameter names. Throws std::invalid_argument naming the
  /// parameter, also for a private parameter that no one reads.
  static EstimatorNodeOptions load(const ros::NodeHandle& private_nh, Phase phase,
                                   const std::set<std::string>& own);
};

class EstimatorNode {
 public:
  virtual ~EstimatorNode() = default;

 protected:
  /// Loads the configuration, applies and logs the overrides, loads the object library and
  /// subscribes to camera_info. `who` names the node in log lines. Throws
  /// std::invalid_argument / std::runtime_error with one clear message.
  EstimatorNode(ros::NodeHandle nh, ros::NodeHandle private_nh, const std::string& who, Phase phase,
                const std::set<std::string>& own_params);

  /// A view that passed the gate: when it arrived, its camera pose and cell.
  struct View {
    ros::WallTime arrival;
    Eigen::Isometry3d camera_pose = Eigen::Isometry3d::Identity();
    ape::Cell2 cell;
  };
  /// The gate: camera_info known, the view stamped after the last move request, TF at its
  /// stamp, the camera over the grid and over the cell the last move answered. A failed move
  /// call is retried here (and the view skipped). False when the view is not to be used.
  bool admit(const std_msgs::Header& header, View* view);

  /// The models' camera for an episode that starts at `view`: camera_info's intrinsics and
  /// the camera's height over the table from TF. It must look straight down (within 2 deg)
  /// from above the top voxel level, and see at least a cell; else false and *why says so.
  /// On success the configuration's camera is set to it.
  bool adoptCamera(const View& view, std::string* why);

  /// After episode.observe() returned `d` for `view`: records the latency, publishes the
  /// progress, then ends the episode (finish()) or moves, paced by ~min_step_period_s. A
  /// refused move stops the episode.
  template <class Model>
  void proceed(ape::pomcp::Episode<Model>& episode, const ape::pomcp::Decision& d,
               const View& view) {
    const ape::pomcp::StepRecord& r = episode.records().back();
    if (d.done) {
      publishProgress(r, static_cast<int>(episode.planner().belief().particles.size()), 0.0, 0.0);
      finish();
      return;
    }
    const double planning_ms = episode.planner().lastPlanStats().elapsed_ms;
    const double latency_ms = (ros::WallTime::now() - view.arrival).toSec() * 1e3 - planning_ms;
    latencies_ms_.push_back(latency_ms);
    pace();
    if (!callMove(d.action, episode.model().agentCell())) {
      if (!mover_.hasPending()) {
        episode.stop(ape::pomcp::StopReason::kMoveFailed, "the move was refused");
        finish();
      }
      return;
    }
    publishProgress(r, static_cast<int>(episode.planner().belief().particles.size()), planning_ms,
                    latency_ms);
  }

  /// The phase's markers for the current belief (header: table frame, now).
  virtual void publishMarkers(const std_msgs::Header& header) = 0;
  /// The phase's result, once the episode is done.
  virtual void finish() = 0;

  /// "phase=... step=N cell=(x,y) ..." on ~status and the log, and the markers.
  void publishProgress(const ape::pomcp::StepRecord& r, int particles, double planning_ms,
                       double latency_ms);
  /// A status line on ~status and the log.
  void publishStatus(const std::string& line);
  std_msgs::Header tableHeader() const;
  /// The planner seed of this phase (the override, else the configuration's).
  uint64_t plannerSeed(const ape::pomcp::PlannerOptions& planner) const {
    return options_.seed ? static_cast<uint64_t>(*options_.seed) : planner.seed;
  }
  double medianLatencyMs() const;

  const std::string who_;
  const Phase phase_;
  EstimatorNodeOptions options_;
  ros::NodeHandle nh_, private_nh_;
  ape::Configuration config_;
  ape::ObjectLibrary library_;
  bool have_intrinsics_ = false;
  ape::Intrinsics intrinsics_;
  MoveCaller mover_;

 private:
  void onCameraInfo(const sensor_msgs::CameraInfoConstPtr& info);
  bool callMove(int action, ape::Cell2 model_cell);
  void pace();

  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  ros::Subscriber info_sub_;
  ros::Publisher status_pub_;
  ros::WallTime last_move_;
  std::vector<double> latencies_ms_;
};

}  // namespace ape_nodes
