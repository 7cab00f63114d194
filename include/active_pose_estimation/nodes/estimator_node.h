// What the two estimator nodes (search_node, pose_estimation_node) share: the configuration
// and its overrides, the camera, the episodes a goal starts, the gate a view must pass, the
// step after an update (progress, pacing, the move), the recovery from a move that failed or
// a camera that is somewhere else than expected, timeouts, progress and diagnostics. Each
// node adds what is its own: its action, the view's conversion to an observation, its
// episode, its markers and its result.
//
// Episodes. Each goal of the node's action starts one; a new goal preempts the running one,
// a cancel stops it at once. An episode is active (the node moves the camera through the Move
// service) when ~active is true and the service is there when it starts; else passive: every
// fresh view that arrives is used where it was taken (the camera moved by someone else, or a
// bag played back), and nothing is moved.
//
// The gate. A view is used when camera_info is known, TF gives the camera's pose in
// ~table_frame at the view's stamp, the camera is over the grid, and the view is fresh:
// active, stamped after the last move request; passive, stamped after the last view used and
// not its copy (a simulator re-publishes its latest frame). In active mode the view must also
// show the cell the last move answered; one of another cell is waited for ~resync_timeout_s
// (views in flight), then believed: the episode continues from where the camera really is
// (a simulator that restarted, a robot moved by hand). A move whose call failed is retried on
// the next view of the cell it starts from, and given up after ~move_give_up_s: the episode
// ends (stop move_failed). No usable view for ~view_timeout_s ends an active episode too
// (stop error), with the reason the views were skipped; a passive one waits (the camera may
// stand still) until its goal is cancelled.

//
// Parameters (private, read once, checked at start-up; a bad or unknown one stops the node
// with one message naming it). ROS wiring:
//   ~config (string, <pkg>/config/ape.yaml)    the configuration (config/configuration.h)
//   ~objects (string, <pkg>/config/objects.yaml)
//   ~move_service (string, "sim/move"), ~table_frame (string, "table")
//   ~active (bool, true)                       false: never move the camera (passive)
//   ~tf_timeout_s (double > 0, 0.5)            wait for TF at a view's stamp
//   ~move_timeout_s (double > 0, 10)           wait for the Move service's answer
//   ~move_give_up_s (double > 0, 30)           end the episode when moves fail this long
//   ~move_wait_s (double > 0, 2)               at an episode's start, wait for the service
//   ~resync_timeout_s (double > 0, 2)          believe a view of an unexpected cell after this
//   ~view_timeout_s (double > 0, 20)           end the episode after this long without a view
//   ~min_step_period_s (double >= 0, 0)        at least this long between moves (demos, rviz)
// Overrides of the configuration (each logged at start-up when set):
//   ~n_sim, ~particles (int >= 1)   both planners' N_sim and K
//   ~seed (int >= 0)                this phase's planner seed (else the configuration's);
//                                   episode k > 1 draws Rng::derive(seed, k - 1)
//   ~max_steps (int >= 1)           this phase's step budget
//   ~placement (flat | upright | any)  this phase's pose hypotheses
//   ~observation (grid | binary)    search_node only
// Publishes: ~progress (EpisodeProgress, every step), /diagnostics (DiagnosticArray, 1 Hz).
//
// Threading: all callbacks, the action's included, on the single ros::spin() thread (the move
// call blocks it, at most ~move_timeout_s, which queues the views of the new pose); the TF
// listener has its own thread, and so does each move call.
#pragma once

#include <optional>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <std_msgs/Header.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "active_pose_estimation/EpisodeProgress.h"
#include "active_pose_estimation/config/configuration.h"
#include "active_pose_estimation/core/grid_moves.h"
#include "active_pose_estimation/core/object_library.h"
#include "active_pose_estimation/nodes/move_caller.h"
#include "active_pose_estimation/nodes/move_tracker.h"
#include "active_pose_estimation/pomcp/episode.h"

namespace ape_nodes {

enum class Phase { kSearch, kPose };

struct EstimatorNodeOptions {
  std::string config_path;   ///< ~config; empty: <package>/config/ape.yaml
  std::string objects_path;  ///< ~objects; empty: <package>/config/objects.yaml
  /// ~sensor: a sensor profile (a name of config/sensors/ or a file) whose model the
  /// estimators assume (ape::sim::adoptSensorModel: its measured error rate and where its
  /// depth returns points); empty: the configuration's values as they are.
  std::string sensor;
  std::string move_service = "sim/move";
  std::string table_frame = "table";
  bool active = true;
  double tf_timeout_s = 0.5;
  double move_timeout_s = 10.0;
  double move_give_up_s = 30.0;
  double move_wait_s = 2.0;
  double resync_timeout_s = 2.0;
  double view_timeout_s = 20.0;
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
  EstimatorNode(ros::NodeHandle nh, ros::NodeHandle private_nh, const std::string& who,
                Phase phase, const std::set<std::string>& own_params);

  /// A view that passed the gate: when it arrived, its camera pose and cell.
  struct View {
    ros::WallTime arrival;
    ros::Time stamp;
    Eigen::Isometry3d camera_pose = Eigen::Isometry3d::Identity();
    ape::Cell2 cell;
    uint64_t hash = 0;
  };

  /// Starts an episode's bookkeeping (the phase's own episode is built on its first view):
  /// config_ afresh from the node's configuration with the budget (`max_steps`; 0: the
  /// configuration's), active or passive (see above), the planner seed (`seed` if not 0, else
  /// the node's). Returns the seed. A goal's own changes to config_ come after it.
  uint64_t beginEpisode(uint64_t seed, int max_steps);
  /// Whether an episode is running (begun and not finished).
  bool running() const { return running_; }
  bool activeEpisode() const { return active_; }
  int budget() const { return budget_; }

  /// The whole handling of one view of the running episode: the gate, the episode built on the
  /// first view (make(view) -> std::unique_ptr<E>; an exception ends the episode), the conversion
  /// (convert(view, observation*) -> bool), the update, the progress, and the move or the end.
  /// E is a SearchEpisode or a PoseEpisode; `hash` identifies the view's data.
  template <class E, class Make, class Convert>
  void handleView(std::unique_ptr<E>& ep, const std_msgs::Header& header, uint64_t hash,
                  Make&& make, Convert&& convert);

  /// Ends the running episode (no more views used) with `reason` and `message`, then calls
  /// finishEpisode() for the phase's result. Nothing when no episode is running.
  void endEpisode(ape::pomcp::StopReason reason, const std::string& message);
  /// The action's preempt callback: cancels the running episode (`run` holds it, null before
  /// the first view), or answers a goal that has not started one yet.
  template <class Server, class Run>
  void preemptEpisode(Server& server, const Run& run) {
    if (running()) {
      if (run) run->episode().stop(ape::pomcp::StopReason::kCancelled, "cancelled");
      endEpisode(ape::pomcp::StopReason::kCancelled, "cancelled");
    } else if (server.isActive()) {
      server.setPreempted();
    }
  }
  /// Answers the action's goal with the ended episode's result: succeeded after its stop
  /// rules (terminal or settled), preempted after a cancel, aborted otherwise. Nothing when
  /// no goal is active (an episode started from a topic, or passive).
  template <class Server, class Result>
  void answerGoal(Server& server, const Result& result) const {
    if (!server.isActive()) return;
    if (stop_ == ape::pomcp::StopReason::kCancelled)
      server.setPreempted(result, result.message);
    else if (ape::pomcp::concluded(stop_))
      server.setSucceeded(result, result.message);
    else
      server.setAborted(result, result.message);
  }
  /// Why the last episode ended (kNone while one runs or before the first).
  ape::pomcp::StopReason stopReason() const { return stop_; }
  const std::string& stopMessage() const { return stop_message_; }

  /// The phase's markers for the current belief (header: table frame, now).
  virtual void publishMarkers(const std_msgs::Header& header) = 0;
  /// The phase's result, once its episode ended (stopReason(), stopMessage()); its episode
  /// object may be missing (the episode could not start).
  virtual void finishEpisode() = 0;
  /// Feedback for the phase's action.
  virtual void publishFeedback(const active_pose_estimation::EpisodeProgress& progress) = 0;
  /// Passive episodes, after each view but the last: what the phase has so far (no one can
  /// tell when a passive camera stops; an estimate should not wait for that).
  virtual void publishInterim() {}

  /// Counts a view that was not used and remembers why (diagnostics, timeouts).
  void skip(const std::string& why);

  std_msgs::Header tableHeader() const;
  double medianLatencyMs() const;
  uint32_t episodeNumber() const { return episode_number_; }

  const std::string who_;
  const Phase phase_;
  EstimatorNodeOptions options_;
  ros::NodeHandle nh_, private_nh_;
  ape::Configuration config_;  ///< the configuration, with the camera of the running episode
  ape::ObjectLibrary library_;
  uint64_t episode_seed_ = 1;

 private:
  void onCameraInfo(const sensor_msgs::CameraInfoConstPtr& info);
  void onTimer(const ros::WallTimerEvent&);
  /// The gate (see above): true and *view filled when the view is to be used.
  bool gate(const std_msgs::Header& header, uint64_t hash, View* view);
  /// The models' camera for an episode that starts at `view` (camera_info's intrinsics; the
  /// height, tilt and yaw from TF); false when it cannot serve (rolled about its optical axis,
  /// tilted too far, too low, no cell in view).
  bool adoptCamera(const View& view, std::string* why);
  /// False (and *why) when `view`'s camera is not the adopted one: turned by more than
  /// kCameraToleranceDeg, or at another height by more than a quarter of a cell.
  bool sameCamera(const View& view, std::string* why) const;
  static constexpr double kCameraToleranceDeg = 2.0;
  /// Active mode, before the update: reconciles the view with the last move. Returns false
  /// when the view is not to be used (waiting, or the failed move was retried instead).
  bool reconcile(const View& view, ape::Cell2 model_cell, int pending_action,
                 ape::pomcp::StopReason* stop, std::string* stop_why);
  /// After the update: the move of `action` from `model_cell`; false when the episode ends.
  bool move(int action, ape::Cell2 model_cell, std::string* stop_why);
  void publishProgress(const ape::pomcp::StepRecord& r, int particles, double latency_ms,
                       const std::string& stop);
  void publishDiagnostics();

  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  ros::Subscriber info_sub_;
  ros::Publisher progress_pub_, diagnostics_pub_;
  ros::WallTimer timer_;
  MoveCaller mover_;

  bool have_intrinsics_ = false;
  ape::Intrinsics intrinsics_;
  ape::Configuration base_config_;  ///< the file's, with the parameters' overrides

  // The running episode.
  bool running_ = false;
  bool active_ = true;
  int budget_ = 0;
  uint32_t episode_number_ = 0;
  ros::Time min_stamp_;        ///< active: views stamped before the last move request are stale
  ros::Time last_used_stamp_;  ///< passive: the last view used
  uint64_t last_used_hash_ = 0;
  MoveTracker tracker_;        ///< the camera between a move request and its views
  ros::WallTime last_move_, last_progress_;
  std::string last_skip_;
  ape::pomcp::StopReason stop_ = ape::pomcp::StopReason::kNone;
  std::string stop_message_;
  std::vector<double> latencies_ms_;
  // Diagnostics.
  std::string state_ = "idle";
  int skipped_ = 0, resyncs_ = 0, move_failures_ = 0;
  active_pose_estimation::EpisodeProgress last_progress_msg_;
};

// ------------------------------------------------------------------------ template

template <class E, class Make, class Convert>
void EstimatorNode::handleView(std::unique_ptr<E>& ep, const std_msgs::Header& header,
                               uint64_t hash, Make&& make, Convert&& convert) {
  if (!running_) return;
  View view;
  if (!gate(header, hash, &view)) return;
  if (!ep) {
    std::string why;
    if (!adoptCamera(view, &why)) {
      endEpisode(ape::pomcp::StopReason::kError, why);
      return;
    }
    try {
      ep = make(view);
    } catch (const std::exception& e) {
      endEpisode(ape::pomcp::StopReason::kError, e.what());
      return;
    }
  } else if (std::string why; !sameCamera(view, &why)) {
    // A camera on its way between cells, or re-mounted: the models know one camera pose per
    // cell. Skipped (and named in the diagnostics) rather than used.
    skip(why);
    ROS_WARN_THROTTLE(5.0, "%s: view skipped: %s", who_.c_str(), why.c_str());
    return;
  }
  auto& episode = ep->episode();
  if (active_) {
    ape::pomcp::StopReason stop = ape::pomcp::StopReason::kNone;
    std::string why;
    if (!reconcile(view, episode.model().agentCell(), episode.pendingAction(), &stop, &why)) {
      if (stop != ape::pomcp::StopReason::kNone) {
        episode.stop(stop, why);
        endEpisode(stop, why);
      }
      return;
    }
  }
  typename std::decay_t<decltype(episode)>::Observation obs;

  if (!convert(view, &obs)) return;
  const ape::pomcp::Decision d = ep->observe(obs, view.cell);
  last_used_stamp_ = view.stamp;
  last_used_hash_ = view.hash;
  last_progress_ = ros::WallTime::now();
  const ape::pomcp::StepRecord& r = episode.records().back();
  const int particles = static_cast<int>(episode.planner().belief().particles.size());
  if (d.done) {
    publishProgress(r, particles, 0.0, ape::pomcp::toString(episode.stopReason()));
    endEpisode(episode.stopReason(), episode.stopMessage());
    return;
  }
  if (!active_) {
    publishProgress(r, particles, 0.0, "");
    publishInterim();
    return;
  }
  const double planning_ms = episode.planner().lastPlanStats().elapsed_ms;
  const double latency_ms = (ros::WallTime::now() - view.arrival).toSec() * 1e3 - planning_ms;
  latencies_ms_.push_back(latency_ms);
  publishProgress(r, particles, latency_ms, "");
  std::string why;
  if (!move(d.action, episode.model().agentCell(), &why)) {
    episode.stop(ape::pomcp::StopReason::kMoveFailed, why);
    endEpisode(ape::pomcp::StopReason::kMoveFailed, why);
  }
}

}  // namespace ape_nodes
