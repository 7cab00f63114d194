#include "active_pose_estimation/nodes/estimator_node.h"

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <diagnostic_msgs/DiagnosticArray.h>

#include "active_pose_estimation/core/rng.h"
#include "active_pose_estimation/nodes/node_params.h"
#include "active_pose_estimation/nodes/sensor_decoding.h"
#include "active_pose_estimation/nodes/tf_helpers.h"

namespace ape_nodes {
namespace {

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f s", s);
  return buf;
}

}  // namespace

// ------------------------------------------------------------------------------ options

EstimatorNodeOptions EstimatorNodeOptions::load(const ros::NodeHandle& nh, Phase phase,
                                                const std::set<std::string>& own) {
  std::set<std::string> known = {
      "config",        "objects",          "move_service",   "table_frame",    "active",
      "tf_timeout_s",  "move_timeout_s",   "move_give_up_s", "move_wait_s",    "resync_timeout_s",
      "view_timeout_s", "min_step_period_s", "n_sim",        "particles",      "seed",
      "max_steps",     "placement",        "sensor"};
  if (phase == Phase::kSearch) known.insert({"observation", "policy"});
  known.insert(own.begin(), own.end());
  refuseUnknownParams(nh, known);
  EstimatorNodeOptions o;
  readParam(nh, "config", &o.config_path);
  readParam(nh, "objects", &o.objects_path);
  readParam(nh, "sensor", &o.sensor);
  readParam(nh, "move_service", &o.move_service);
  readParam(nh, "table_frame", &o.table_frame);
  readParam(nh, "active", &o.active);
  readParam(nh, "tf_timeout_s", &o.tf_timeout_s);
  readParam(nh, "move_timeout_s", &o.move_timeout_s);
  readParam(nh, "move_give_up_s", &o.move_give_up_s);
  readParam(nh, "move_wait_s", &o.move_wait_s);
  readParam(nh, "resync_timeout_s", &o.resync_timeout_s);
  readParam(nh, "view_timeout_s", &o.view_timeout_s);
  readParam(nh, "min_step_period_s", &o.min_step_period_s);
  readOptionalParam(nh, "n_sim", &o.overrides.num_simulations);
  readOptionalParam(nh, "particles", &o.overrides.num_particles);
  readOptionalParam(nh, "seed", &o.seed);
  readOptionalParam(nh, "max_steps", phase == Phase::kSearch ? &o.overrides.search_max_steps
                                                             : &o.overrides.pose_max_steps);
  readOptionalParam(nh, "placement", phase == Phase::kSearch ? &o.overrides.search_placement
                                                             : &o.overrides.pose_placement);
  if (phase == Phase::kSearch) {
    readOptionalParam(nh, "observation", &o.overrides.observation);
    readOptionalParam(nh, "policy", &o.overrides.policy);
  }
  o.config_path = resolveConfigPath("config", o.config_path, "config/ape.yaml");
  o.objects_path = resolveConfigPath("objects", o.objects_path, "config/objects.yaml");
  auto fail = [](const std::string& name, const std::string& why) {
    throw std::invalid_argument("~" + name + ": " + why);
  };
  auto positive = [&](const char* name, double v) {
    if (!(v > 0.0) || !std::isfinite(v)) fail(name, "must be a finite number > 0");
  };
  if (o.seed && *o.seed < 0) fail("seed", "must be >= 0");
  if (o.move_service.empty()) fail("move_service", "must not be empty");
  if (o.table_frame.empty()) fail("table_frame", "must not be empty");
  positive("tf_timeout_s", o.tf_timeout_s);
  positive("move_timeout_s", o.move_timeout_s);
  positive("move_give_up_s", o.move_give_up_s);
  positive("move_wait_s", o.move_wait_s);
  positive("resync_timeout_s", o.resync_timeout_s);
  positive("view_timeout_s", o.view_timeout_s);
  if (!(o.min_step_period_s >= 0.0) || !std::isfinite(o.min_step_period_s))
    fail("min_step_period_s", "must be a finite number >= 0");
  return o;
}

// ------------------------------------------------------------------------------ node

EstimatorNode::EstimatorNode(ros::NodeHandle nh, ros::NodeHandle private_nh,
                             const std::string& who, Phase phase,
                             const std::set<std::string>& own_params)
    : who_(who),
      phase_(phase),
      options_(EstimatorNodeOptions::load(private_nh, phase, own_params)),
      nh_(nh),
      private_nh_(private_nh),
      tf_listener_(tf_buffer_) {
  config_ = ape::loadConfigurationFile(options_.config_path);
  options_.overrides.applyTo(&config_, "~");
  if (!options_.sensor.empty()) {
    const ape::sim::SensorProfile profile = loadSensorParam(options_.sensor);
    ape::sim::adoptSensorModel(profile, &config_.shared);
    const ape::VisibilityOptions& v = config_.shared.visibility;
    ROS_INFO("%s: assumes the sensor %s: error.cell_flip_probability %.3f, depth %.3f to %.3f m, "
             "stereo baseline %.3f m",
             who_.c_str(), profile.name.c_str(), config_.shared.error.cell_flip_probability,
             v.min_depth_m, v.max_depth_m, v.stereo_baseline_m);
  }
  base_config_ = config_;
  const std::string changed = options_.overrides.describe();
  if (!changed.empty() || options_.seed)
    ROS_INFO("%s: %s overridden by parameters: %s%s%s", who_.c_str(),
             options_.config_path.c_str(), changed.c_str(), changed.empty() ? "" : " ",
             options_.seed ? ("seed=" + std::to_string(*options_.seed)).c_str() : "");
  library_ = ape::ObjectLibrary::loadFile(options_.objects_path);
  progress_pub_ = private_nh_.advertise<active_pose_estimation::EpisodeProgress>("progress", 10);
  diagnostics_pub_ = nh_.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
  mover_ = MoveCaller(nh_, options_.move_service, options_.move_timeout_s);
  MoveTracker::Timeouts timeouts;
  timeouts.resync_s = options_.resync_timeout_s;
  timeouts.give_up_s = options_.move_give_up_s;
  tracker_ = MoveTracker(timeouts);
  info_sub_ = nh_.subscribe("camera/rgb/camera_info", 1, &EstimatorNode::onCameraInfo, this);
  timer_ = nh_.createWallTimer(ros::WallDuration(1.0), &EstimatorNode::onTimer, this);
}

void EstimatorNode::onCameraInfo(const sensor_msgs::CameraInfoConstPtr& info) {
  try {
    intrinsics_ = intrinsicsFromCameraInfo(*info);
    have_intrinsics_ = true;
    if (hasDistortion(*info))
      ROS_WARN_ONCE("%s: camera_info has non-zero distortion coefficients; the models assume a "
                    "rectified image (remap camera/rgb/image_raw to image_rect_color)",
                    who_.c_str());

  } catch (const std::exception& e) {
    ROS_ERROR_THROTTLE(5.0, "%s: camera_info rejected: %s", who_.c_str(), e.what());
  }
}

uint64_t EstimatorNode::beginEpisode(uint64_t seed, int max_steps) {
  ++episode_number_;
  config_ = base_config_;  // each episode: its goal's budget, the camera of its first view
  const uint64_t base = options_.seed ? static_cast<uint64_t>(*options_.seed)
                                      : (phase_ == Phase::kSearch ? config_.search.planner.seed
                                                                  : config_.pose.planner.seed);
  episode_seed_ = seed != 0 ? seed
                            : (episode_number_ == 1 ? base : ape::Rng::derive(base, episode_number_ - 1));
  int& configured = phase_ == Phase::kSearch ? config_.search.max_steps : config_.pose.max_steps;
  if (max_steps > 0) configured = max_steps;
  budget_ = configured;
  running_ = true;
  active_ = options_.active && mover_.available(options_.move_wait_s);
  if (options_.active && !active_)
    ROS_WARN("%s: no %s server within %.1f s: passive episode (views used as they come)",
             who_.c_str(), nh_.resolveName(options_.move_service).c_str(), options_.move_wait_s);
  min_stamp_ = ros::Time(0);
  last_used_stamp_ = ros::Time(0);
  last_used_hash_ = 0;
  tracker_.reset();
  last_progress_ = ros::WallTime::now();
  last_skip_.clear();
  stop_ = ape::pomcp::StopReason::kNone;
  stop_message_.clear();
  latencies_ms_.clear();
  state_ = active_ ? "running" : "running (passive)";
  ROS_INFO("%s: episode %u (%s, seed %llu, budget %d)", who_.c_str(), episode_number_,
           active_ ? "active" : "passive", static_cast<unsigned long long>(episode_seed_), budget_);
  return episode_seed_;
}

void EstimatorNode::endEpisode(ape::pomcp::StopReason reason, const std::string& message) {
  if (!running_) return;
  running_ = false;
  stop_ = reason;
  stop_message_ = message;
  using ape::pomcp::StopReason;
  if (reason == StopReason::kMoveFailed || reason == StopReason::kError)
    ROS_ERROR("%s: episode %u ends (%s): %s", who_.c_str(), episode_number_,
              ape::pomcp::toString(reason), message.c_str());
  else if (reason == StopReason::kCancelled)
    ROS_INFO("%s: episode %u cancelled", who_.c_str(), episode_number_);
  state_ = (reason == StopReason::kMoveFailed || reason == StopReason::kError)
               ? "idle; the last episode ended (" + std::string(ape::pomcp::toString(reason)) +
                     "): " + message
               : "idle";
  finishEpisode();
}

void EstimatorNode::skip(const std::string& why) {
  ++skipped_;
  last_skip_ = why;
}

bool EstimatorNode::gate(const std_msgs::Header& header, uint64_t hash, View* view) {
  view->arrival = ros::WallTime::now();
  view->stamp = header.stamp;
  view->hash = hash;
  if (!have_intrinsics_) {
    skip("no camera_info yet");
    ROS_WARN_THROTTLE(5.0, "%s: no camera_info yet, view skipped", who_.c_str());
    return false;
  }
  if (active_ ? header.stamp < min_stamp_ : header.stamp <= last_used_stamp_) {
    skip("views older than the last move");
    ROS_DEBUG("%s: view older than the last move or view used, skipped", who_.c_str());
    return false;
  }
  if (!active_ && hash == last_used_hash_ && last_used_hash_ != 0) {
    skip("copies of the last view");  // a re-publication of the view used last
    return false;
  }
  if (!cameraViewAt(tf_buffer_, options_.table_frame, header, options_.tf_timeout_s,
                    config_.shared.grid, who_.c_str(), &view->camera_pose, &view->cell)) {
    skip("no TF " + options_.table_frame + " -> " + header.frame_id +
         " at the view's stamp, or the camera is not over the grid");
    return false;
  }
  return true;
}

bool EstimatorNode::adoptCamera(const View& view, std::string* why) {
  // The models take the camera's orientation over a cell as its tilt and yaw (CameraSpec); a
  // camera rolled about its optical axis as well is one they cannot describe.
  const ape::CameraAngles angles = ape::cameraAngles(view.camera_pose.linear());
  if (!(angles.tilt_deg <= ape::CameraSpec::kMaxTiltDeg)) {
    *why = "the camera's optical axis is " + std::to_string(angles.tilt_deg) +
           " deg from straight down; the models take at most " +
           std::to_string(ape::CameraSpec::kMaxTiltDeg) + " deg";
    return false;
  }
  if (!(angles.residual_deg <= kCameraToleranceDeg)) {
    *why = "the camera is rolled " + std::to_string(angles.residual_deg) +
           " deg about its optical axis away from a pure tilt about its x axis (tilt " +
           std::to_string(angles.tilt_deg) + " deg); the models tilt a camera towards the "
           "top of its image only";
    return false;
  }
  ape::CameraSpec camera;
  camera.intrinsics = intrinsics_;
  camera.height_m = view.camera_pose.translation().z();
  camera.tilt_deg = angles.tilt_deg;
  camera.yaw_deg = angles.yaw_deg;
  ape::Configuration trial = config_;
  trial.shared.camera = camera;
  try {
    trial.validate();
    const ape::SharedOptions& shared = trial.shared;
    (void)ape::sharedViewRaster(camera, shared.grid.cell_size_m, shared.grid.levels,
                                shared.grid_rules);  // refuses a view no cell fits in
  } catch (const std::exception& e) {
    *why = std::string("the camera cannot be used: ") + e.what();
    return false;
  }
  const ape::CameraCells cells = ape::cameraCells(trial.shared.grid, camera);
  if (!cells.contains(view.cell)) {
    *why = "the camera is over (" + std::to_string(view.cell.x) + ", " +
           std::to_string(view.cell.y) + "), off the grid and the cells beyond it from which "
           "this camera sees the table (" + cells.describe() + ")";
    return false;
  }
  config_ = trial;
  ROS_INFO("%s: start over cell (%d, %d); camera %d x %d px, fx %.1f, %.3f m up, tilt %.1f deg, "
           "yaw %.1f deg",
           who_.c_str(), view.cell.x, view.cell.y, intrinsics_.width, intrinsics_.height,
           intrinsics_.fx, camera.height_m, camera.tilt_deg, camera.yaw_deg);
  return true;
}

bool EstimatorNode::sameCamera(const View& view, std::string* why) const {
  const ape::CameraSpec& adopted = config_.shared.camera;
  const Eigen::AngleAxisd turn(adopted.orientation().transpose() * view.camera_pose.linear());
  const double turn_deg = std::abs(turn.angle()) * 180.0 / M_PI;
  const double dz = view.camera_pose.translation().z() - adopted.height_m;
  if (turn_deg <= kCameraToleranceDeg && std::abs(dz) <= 0.25 * config_.shared.grid.cell_size_m)
    return true;
  char text[200];
  std::snprintf(text, sizeof text,
                "the camera is turned %.1f deg and %.1f mm higher than over the episode's first "
                "cell; the models assume one camera orientation and height at every cell",
                turn_deg, 1e3 * dz);
  *why = text;
  return false;
}

bool EstimatorNode::reconcile(const View& view, ape::Cell2 model_cell, int pending,
                              ape::pomcp::StopReason* stop, std::string* stop_why) {
  const MoveTracker::State before = tracker_.state();
  const ape::Cell2 expected = tracker_.expected();
  switch (tracker_.onView(view.cell, model_cell, pending, ros::WallTime::now().toSec())) {
    case MoveTracker::Verdict::kUse:
      return true;
    case MoveTracker::Verdict::kResync:
      if (before == MoveTracker::State::kFailed)
        ROS_WARN("%s: the camera is over (%d, %d), not (%d, %d) where the failed move started: "
                 "continuing from there",
                 who_.c_str(), view.cell.x, view.cell.y, model_cell.x, model_cell.y);
      else
        ROS_WARN("%s: the camera stays over (%d, %d), not (%d, %d) as the move answered: "
                 "continuing from there",
                 who_.c_str(), view.cell.x, view.cell.y, expected.x, expected.y);
      ++resyncs_;
      return true;
    case MoveTracker::Verdict::kWait:
      if (before != MoveTracker::State::kFailed) {
        skip("views of another cell than the move answered");
        ROS_WARN_THROTTLE(2.0, "%s: view of cell (%d, %d), waiting for (%d, %d)", who_.c_str(),
                          view.cell.x, view.cell.y, expected.x, expected.y);
      }
      return false;
    case MoveTracker::Verdict::kRetry:
      if (!move(pending, model_cell, stop_why)) *stop = ape::pomcp::StopReason::kMoveFailed;
      return false;
    case MoveTracker::Verdict::kGiveUp:
      *stop = ape::pomcp::StopReason::kMoveFailed;
      *stop_why = "no move for " + seconds(options_.move_give_up_s) + ": " + tracker_.lastError();
      return false;
  }
  return false;
}

bool EstimatorNode::move(int action, ape::Cell2 model_cell, std::string* stop_why) {
  if (options_.min_step_period_s > 0.0) {
    const double wait_s = options_.min_step_period_s - (ros::WallTime::now() - last_move_).toSec();
    if (wait_s > 0.0) ros::WallDuration(wait_s).sleep();
  }
  min_stamp_ = ros::Time::now();
  tracker_.requested(ros::WallTime::now().toSec());
  const MoveCaller::Answer a = mover_.call(action);
  switch (a.outcome) {
    case MoveCaller::Outcome::kMoved: {
      last_move_ = ros::WallTime::now();
      tracker_.moved(a.cell);
      const ape::Cell2 predicted = ape::moveCell(model_cell, action);
      if (predicted != a.cell)
        ROS_WARN("%s: moved %s to (%d, %d), the model expected (%d, %d)", who_.c_str(),
                 ape::actionName(action), a.cell.x, a.cell.y, predicted.x, predicted.y);
      return true;
    }
    case MoveCaller::Outcome::kRefused:
      *stop_why = std::string("move ") + ape::actionName(action) + " refused: " + a.message;
      ROS_ERROR("%s: %s", who_.c_str(), stop_why->c_str());
      return false;
    case MoveCaller::Outcome::kFailed:
      ++move_failures_;
      ROS_WARN_THROTTLE(2.0, "%s: %s; retrying on the next view", who_.c_str(), a.message.c_str());
      if (!tracker_.failed(a.message, ros::WallTime::now().toSec())) {
        *stop_why = "no move for " + seconds(options_.move_give_up_s) + ": " + a.message;
        return false;
      }
      return true;
  }
  return true;
}

void EstimatorNode::onTimer(const ros::WallTimerEvent&) {
  // Passive, a camera that stands still is no fault: the episode waits for the goal's cancel.
  if (running_ && active_ &&
      (ros::WallTime::now() - last_progress_).toSec() > options_.view_timeout_s) {

    endEpisode(ape::pomcp::StopReason::kError,
               "no usable view for " + seconds(options_.view_timeout_s) +
                   (last_skip_.empty() ? "" : " (" + last_skip_ + ")"));
  }
  publishDiagnostics();
}

std_msgs::Header EstimatorNode::tableHeader() const {
  std_msgs::Header header;
  header.frame_id = options_.table_frame;
  header.stamp = ros::Time::now();
  return header;
}

void EstimatorNode::publishProgress(const ape::pomcp::StepRecord& r, int particles,
                                    double latency_ms, const std::string& stop) {
  const std_msgs::Header header = tableHeader();
  publishMarkers(header);
  active_pose_estimation::EpisodeProgress p;
  p.header = header;
  p.phase = phase_ == Phase::kSearch ? "search" : "pose";
  p.episode = episode_number_;
  p.step = r.step;
  p.max_steps = budget_;
  p.active = active_;
  p.cell_x = r.agent.x;
  p.cell_y = r.agent.y;
  p.particles = static_cast<uint32_t>(particles);
  p.distinct = static_cast<uint32_t>(r.belief.distinct);
  p.top_share = r.belief.top_share;
  p.entropy_bits = r.belief.entropy_bits;
  p.planning_ms = r.planning_ms;
  p.latency_ms = latency_ms;
  p.stop = stop;
  progress_pub_.publish(p);
  publishFeedback(p);
  last_progress_msg_ = p;
  ROS_INFO("%s: episode %u step %d/%d cell (%d, %d) top share %.3f (%u distinct) entropy %.2f "
           "bit planning %.2f ms latency %.2f ms%s%s",
           who_.c_str(), p.episode, p.step, p.max_steps, p.cell_x, p.cell_y, p.top_share,
           p.distinct, p.entropy_bits, p.planning_ms, p.latency_ms, stop.empty() ? "" : " stop ",
           stop.c_str());
}

void EstimatorNode::publishDiagnostics() {
  diagnostic_msgs::DiagnosticArray array;
  array.header.stamp = ros::Time::now();
  diagnostic_msgs::DiagnosticStatus s;
  s.name = who_ + ": episodes";
  s.hardware_id = "active_pose_estimation";
  s.level = diagnostic_msgs::DiagnosticStatus::OK;
  s.message = state_;
  if (running_ && !last_skip_.empty() && (ros::WallTime::now() - last_progress_).toSec() > 2.0) {
    s.level = diagnostic_msgs::DiagnosticStatus::WARN;
    s.message = "waiting for a usable view: " + last_skip_;
  } else if (!running_ && (stop_ == ape::pomcp::StopReason::kMoveFailed ||
                           stop_ == ape::pomcp::StopReason::kError)) {
    s.level = diagnostic_msgs::DiagnosticStatus::ERROR;
  }

  auto kv = [&](const std::string& k, const std::string& v) {
    diagnostic_msgs::KeyValue x;
    x.key = k;
    x.value = v;
    s.values.push_back(x);
  };
  kv("episode", std::to_string(episode_number_));
  kv("active", active_ ? "true" : "false");
  kv("step", std::to_string(last_progress_msg_.step));
  kv("top_share", std::to_string(last_progress_msg_.top_share));
  kv("views_skipped", std::to_string(skipped_));
  kv("resyncs", std::to_string(resyncs_));
  kv("move_failures", std::to_string(move_failures_));
  kv("move_state", toString(tracker_.state()));
  kv("latency_median_ms", std::to_string(medianLatencyMs()));
  array.status.push_back(s);
  diagnostics_pub_.publish(array);
}

double EstimatorNode::medianLatencyMs() const { return median(latencies_ms_); }

}  // namespace ape_nodes
