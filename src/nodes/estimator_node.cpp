#include "active_pose_estimation/nodes/estimator_node.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "active_pose_estimation/nodes/belief_conversions.h"
#include "active_pose_estimation/nodes/node_params.h"

namespace ape_nodes {

// ------------------------------------------------------------------------------ options

EstimatorNodeOptions EstimatorNodeOptions::load(const ros::NodeHandle& nh, Phase phase,
                                                const std::set<std::string>& own) {
  std::set<std::string> known = {"config",       "objects",   "move_service",     "table_frame",
                                 "tf_timeout_s", "n_sim",     "particles",        "seed",
                                 "max_steps",    "placement", "min_step_period_s"};
  if (phase == Phase::kSearch) known.insert("observation");
  known.insert(own.begin(), own.end());
  refuseUnknownParams(nh, known);
  EstimatorNodeOptions o;
  readParam(nh, "config", &o.config_path);
  readParam(nh, "objects", &o.objects_path);
  readParam(nh, "move_service", &o.move_service);
  readParam(nh, "table_frame", &o.table_frame);
  readParam(nh, "tf_timeout_s", &o.tf_timeout_s);
  readParam(nh, "min_step_period_s", &o.min_step_period_s);
  readOptionalParam(nh, "n_sim", &o.overrides.num_simulations);
  readOptionalParam(nh, "particles", &o.overrides.num_particles);
  readOptionalParam(nh, "seed", &o.seed);
  readOptionalParam(
      nh, "max_steps",
      phase == Phase::kSearch ? &o.overrides.search_max_steps : &o.overrides.pose_max_steps);
  readOptionalParam(
      nh, "placement",
      phase == Phase::kSearch ? &o.overrides.search_placement : &o.overrides.pose_placement);
  if (phase == Phase::kSearch) readOptionalParam(nh, "observation", &o.overrides.observation);
  o.config_path = resolveConfigPath("config", o.config_path, "config/ape.yaml");
  o.objects_path = resolveConfigPath("objects", o.objects_path, "config/objects.yaml");
  auto fail = [](const std::string& name, const std::string& why) {
    throw std::invalid_argument("~" + name + ": " + why);
  };
  if (o.seed && *o.seed < 0) fail("seed", "must be >= 0");
  if (o.move_service.empty()) fail("move_service", "must not be empty");
  if (o.table_frame.empty()) fail("table_frame", "must not be empty");
  if (!(o.tf_timeout_s > 0.0) || !std::isfinite(o.tf_timeout_s))
    fail("tf_timeout_s", "must be > 0");
  if (!(o.min_step_period_s >= 0.0) || !std::isfinite(o.min_step_period_s))
    fail("min_step_period_s", "must be >= 0");
  return o;
}

// ------------------------------------------------------------------------------ node

EstimatorNode::EstimatorNode(ros::NodeHandle nh, ros::NodeHandle private_nh, const std::string& who,
                             Phase phase, const std::set<std::string>& own_params)
    : who_(who),
      phase_(phase),
      options_(EstimatorNodeOptions::load(private_nh, phase, own_params)),
      nh_(nh),
      private_nh_(private_nh),
      tf_listener_(tf_buffer_) {
  config_ = ape::loadConfigurationFile(options_.config_path);
  options_.overrides.applyTo(&config_, "~");
  const std::string changed = options_.overrides.describe();
  if (!changed.empty() || options_.seed)
    ROS_INFO("%s: %s overridden by parameters: %s%s%s", who_.c_str(), options_.config_path.c_str(),
             changed.c_str(), changed.empty() ? "" : " ",
             options_.seed ? ("seed=" + std::to_string(*options_.seed)).c_str() : "");
  library_ = ape::ObjectLibrary::loadFile(options_.objects_path);
  status_pub_ = private_nh_.advertise<std_msgs::String>("status", 10, true);
  mover_ = MoveCaller(nh_, options_.move_service, who_);
  info_sub_ = nh_.subscribe("camera/rgb/camera_info", 1, &EstimatorNode::onCameraInfo, this);
}

void EstimatorNode::onCameraInfo(const sensor_msgs::CameraInfoConstPtr& info) {
  try {
    intrinsics_ = intrinsicsFromCameraInfo(*info);
    have_intrinsics_ = true;
  } catch (const std::exception& e) {
    ROS_ERROR_THROTTLE(5.0, "%s: camera_info rejected: %s", who_.c_str(), e.what());
  }
}

bool EstimatorNode::admit(const std_msgs::Header& header, View* view) {
  view->arrival = ros::WallTime::now();
  if (!have_intrinsics_) {
    ROS_WARN_THROTTLE(5.0, "%s: no camera_info yet, view skipped", who_.c_str());
    return false;
  }
  if (!mover_.isFresh(header.stamp)) {
    ROS_DEBUG("%s: view stamped before the last move request, skipped", who_.c_str());
    return false;
  }
  if (!cameraViewAt(tf_buffer_, options_.table_frame, header, options_.tf_timeout_s, config_.grid(),
                    who_.c_str(), &view->camera_pose, &view->cell))
    return false;
  if (!mover_.showsExpectedCell(view->cell)) {
    ROS_DEBUG("%s: view of cell (%d, %d), waiting for (%d, %d)", who_.c_str(), view->cell.x,
              view->cell.y, mover_.expectedCell().x, mover_.expectedCell().y);
    return false;
  }
  if (mover_.hasPending()) {  // the last move call failed: retry before observing again
    if (!mover_.call(mover_.pending()) && !mover_.hasPending()) finish();
    return false;
  }
  return true;
}

bool EstimatorNode::adoptCamera(const View& view, std::string* why) {
  const Eigen::Vector3d optical_z = view.camera_pose.linear().col(2);
  const double tilt_deg = std::acos(std::clamp(-optical_z.z(), -1.0, 1.0)) * 180.0 / M_PI;
  if (!(tilt_deg <= 2.0)) {
    *why = "the camera's optical axis is " + std::to_string(tilt_deg) +
           " deg from straight down; the models assume a camera looking down";
    return false;
  }
  ape::CameraSpec camera;
  camera.intrinsics = intrinsics_;
  camera.height_m = view.camera_pose.translation().z();
  ape::Configuration trial = config_;
  trial.setCamera(camera);
  try {
    trial.validate();
    (void)ape::ViewRaster(camera, trial.grid().cell_size_m, trial.grid().levels,
                          trial.search.grid_rules);  // refuses a view no cell fits in
  } catch (const std::exception& e) {
    *why = std::string("the camera cannot be used: ") + e.what();
    return false;
  }
  config_ = trial;
  return true;
}

bool EstimatorNode::callMove(int action, ape::Cell2 model_cell) {
  if (!mover_.call(action)) return false;
  last_move_ = ros::WallTime::now();
  const ape::Cell2 predicted = ape::moveCell(model_cell, action);
  if (predicted != mover_.expectedCell())
    ROS_WARN("%s: moved %s to (%d, %d), the model expected (%d, %d)", who_.c_str(),
             ape::actionName(action), mover_.expectedCell().x, mover_.expectedCell().y, predicted.x,
             predicted.y);
  return true;
}

void EstimatorNode::pace() {
  if (options_.min_step_period_s <= 0.0) return;
  const double wait_s = options_.min_step_period_s - (ros::WallTime::now() - last_move_).toSec();
  if (wait_s > 0.0) ros::WallDuration(wait_s).sleep();
}

std_msgs::Header EstimatorNode::tableHeader() const {
  std_msgs::Header header;
  header.frame_id = options_.table_frame;
  header.stamp = ros::Time::now();
  return header;
}

void EstimatorNode::publishStatus(const std::string& line) {
  std_msgs::String status;
  status.data = line;
  status_pub_.publish(status);
  ROS_INFO_STREAM(who_ << ": " << line);
}

void EstimatorNode::publishProgress(const ape::pomcp::StepRecord& r, int particles,
                                    double planning_ms, double latency_ms) {
  publishMarkers(tableHeader());
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(3);
  s << "phase=" << (phase_ == Phase::kSearch ? "search" : "pose") << " step=" << r.step << " cell=("
    << r.agent.x << "," << r.agent.y << ") particles=" << particles
    << " entropy_bits=" << r.belief.entropy_bits << " top_share=" << r.belief.top_share
    << " distinct=" << r.belief.distinct << " planning_ms=" << planning_ms
    << " latency_ms=" << latency_ms << (r.belief.terminal ? " terminal=1" : "");
  publishStatus(s.str());
}

double EstimatorNode::medianLatencyMs() const {
  return median(latencies_ms_);
}

}  // namespace ape_nodes
