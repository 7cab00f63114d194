#include "active_pose_estimation/nodes/sim_node.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "active_pose_estimation/config/configuration.h"
#include "active_pose_estimation/core/grid_moves.h"
#include "active_pose_estimation/core/rng.h"
#include "active_pose_estimation/core/yaml_util.h"
#include "active_pose_estimation/nodes/conversions.h"
#include "active_pose_estimation/nodes/node_params.h"
#include "active_pose_estimation/sim/scene_world.h"

namespace ape_nodes {

// Move.srv's directions are the core's actions (core/grid_moves.h): one table.
using MoveRequest = active_pose_estimation::Move::Request;
static_assert(int{MoveRequest::NORTH} == int{ape::kNorth} &&
                  int{MoveRequest::EAST} == int{ape::kEast} &&
                  int{MoveRequest::SOUTH} == int{ape::kSouth} &&
                  int{MoveRequest::WEST} == int{ape::kWest},
              "Move.srv's directions differ from ape::Action");

namespace {

bool fileExists(const std::string& path) { return std::ifstream(path).good(); }

std::string parentFolder(const std::string& path) {
  const std::filesystem::path p = std::filesystem::weakly_canonical(path);
  return p.parent_path().string();
}

std::vector<std::string> splitList(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ':'))
    if (!item.empty()) out.push_back(item);
  return out;
}

}  // namespace

// ------------------------------------------------------------------------------ options

SimNodeOptions SimNodeOptions::load(const ros::NodeHandle& nh) {
  // A private parameter read below by no one (a typo, another node's) stops the node naming it.
  refuseUnknownParams(nh, {"scene", "objects", "urdf", "seed", "config", "image_width_px",
                           "image_height_px", "fov_x_deg", "camera_tilt_deg", "camera_yaw_deg",
                           "sensor", "arm_error", "depth_noise_sigma_m", "colour_noise_sigma",
                           "publish_rate_hz", "world_frame", "table_frame", "base_frame",
                           "camera_frame", "scene_folders"});
  SimNodeOptions o;
  readParam(nh, "scene", &o.scene);
  readParam(nh, "objects", &o.objects_path);
  readParam(nh, "urdf", &o.urdf_path);
  readParam(nh, "seed", &o.seed);
  readParam(nh, "config", &o.config_path);
  readParam(nh, "image_width_px", &o.image_width_px);
  readParam(nh, "image_height_px", &o.image_height_px);
  readParam(nh, "fov_x_deg", &o.fov_x_deg);
  readParam(nh, "camera_tilt_deg", &o.camera_tilt_deg);
  readParam(nh, "camera_yaw_deg", &o.camera_yaw_deg);
  readParam(nh, "sensor", &o.sensor);
  readParam(nh, "arm_error", &o.arm_error);
  readParam(nh, "depth_noise_sigma_m", &o.depth_noise_sigma_m);
  readParam(nh, "colour_noise_sigma", &o.colour_noise_sigma);
  readParam(nh, "publish_rate_hz", &o.publish_rate_hz);
  readParam(nh, "world_frame", &o.world_frame);
  readParam(nh, "table_frame", &o.table_frame);
  readParam(nh, "base_frame", &o.base_frame);
  readParam(nh, "camera_frame", &o.camera_frame);
  readParam(nh, "scene_folders", &o.scene_folders);
  if (o.objects_path.empty()) o.objects_path = packageDirectory() + "/config/objects.yaml";
  if (o.urdf_path.empty()) o.urdf_path = packageDirectory() + "/urdf/panda.urdf";
  o.config_path = resolveConfigPath("config", o.config_path, "config/ape.yaml");
  try {
    o.camera = ape::loadConfigurationFile(o.config_path).shared.camera;
  } catch (const std::exception& e) {
    throw std::invalid_argument(std::string("~config: ") + e.what());
  }
  o.sensor_profile = loadSensorParam(o.sensor);
  o.validate();
  // The overrides, on the configuration's camera.
  ape::Intrinsics& K = o.camera.intrinsics;
  const double fov_rad = o.fov_x_deg > 0.0 ? o.fov_x_deg * M_PI / 180.0
                                           : 2.0 * std::atan(0.5 * K.width / K.fx);
  K = ape::Intrinsics::fromFieldOfView(o.image_width_px > 0 ? o.image_width_px : K.width,
                                       o.image_height_px > 0 ? o.image_height_px : K.height,
                                       fov_rad);
  if (!std::isnan(o.camera_tilt_deg)) o.camera.tilt_deg = o.camera_tilt_deg;
  if (!std::isnan(o.camera_yaw_deg)) o.camera.yaw_deg = o.camera_yaw_deg;
  try {
    o.camera.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("~config / the camera parameters: ") + e.what());
  }
  return o;
}

void SimNodeOptions::validate() const {
  auto fail = [](const std::string& name, const std::string& why) {
    throw std::invalid_argument("~" + name + ": " + why);
  };
  if (scene.empty()) fail("scene", "must name a scene file or config/scenes/<name>");
  if (!fileExists(objects_path)) fail("objects", "cannot read '" + objects_path + "'");
  if (!fileExists(urdf_path)) fail("urdf", "cannot read '" + urdf_path + "'");
  if (seed < 0) fail("seed", "must be >= 0 (0: the scene's own seed)");
  if (image_width_px < 0 || image_width_px > 4096)
    fail("image_width_px", "must be 1..4096 (0: the configuration's)");
  if (image_height_px < 0 || image_height_px > 4096)
    fail("image_height_px", "must be 1..4096 (0: the configuration's)");
  if (!(fov_x_deg >= 0.0 && fov_x_deg < 179.0))
    fail("fov_x_deg", "must be in [0, 179) (0: the configuration's)");
  if (!std::isnan(camera_tilt_deg) &&
      !(camera_tilt_deg >= 0.0 && camera_tilt_deg <= ape::CameraSpec::kMaxTiltDeg))
    fail("camera_tilt_deg",
         "must be in [0, " + std::to_string(static_cast<int>(ape::CameraSpec::kMaxTiltDeg)) + "]");
  if (!std::isnan(camera_yaw_deg) && !(std::abs(camera_yaw_deg) < 360.0))
    fail("camera_yaw_deg", "must be in (-360, 360)");
  // NaN: not given, the profile's value.
  if (!std::isnan(depth_noise_sigma_m)) {
    if (!(depth_noise_sigma_m >= 0.0) || !std::isfinite(depth_noise_sigma_m))
      fail("depth_noise_sigma_m", "must be a finite value >= 0");
    if (sensor_profile.depth.stereo())
      fail("depth_noise_sigma_m", "the sensor '" + sensor_profile.name +
                                      "' has a stereo depth model; its noise grows with the "
                                      "range (edit the profile instead)");
  }
  if (arm_error && !sensor_profile.arm.any())
    fail("arm_error", "the sensor '" + sensor_profile.name + "' has no arm errors");
  if (!std::isnan(colour_noise_sigma) &&
      (!(colour_noise_sigma >= 0.0) || !std::isfinite(colour_noise_sigma)))
    fail("colour_noise_sigma", "must be a finite value >= 0");
  if (!(publish_rate_hz >= 0.0) || !std::isfinite(publish_rate_hz))
    fail("publish_rate_hz", "must be a finite value >= 0 (0: no re-publication)");
  const std::vector<std::pair<const char*, const std::string*>> frames = {
      {"world_frame", &world_frame}, {"table_frame", &table_frame},
      {"base_frame", &base_frame}, {"camera_frame", &camera_frame}};
  for (const auto& [name, value] : frames)
    if (value->empty()) fail(name, "must not be empty");
}

std::string resolveScenePath(const std::string& scene, const std::string& package_dir) {
  return ape::resolveShippedFile(scene, package_dir, "scenes", "scene", "a scene");
}

ape::Scene loadScene(const std::string& path, const ape::ObjectLibrary& library, uint64_t seed) {
  if (seed == 0) return ape::loadSceneFile(path, library);
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  if (!root.IsMap()) throw std::runtime_error(path + ": not a YAML map");
  root["seed"] = seed;
  return ape::loadSceneString(YAML::Dump(root), library, path);
}

// ------------------------------------------------------------------------------ node

SimNode::SimNode(ros::NodeHandle nh, ros::NodeHandle private_nh)
    : options_(SimNodeOptions::load(private_nh)), nh_(nh), private_nh_(private_nh) {
  try {
    library_ = ape::ObjectLibrary::loadFile(options_.objects_path);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("~objects: ") + e.what());
  }
  try {
    scene_path_ = resolveScenePath(options_.scene, packageDirectory());
    scene_folders_ = {packageDirectory() + "/config/scenes"};
    scene_folders_.push_back(parentFolder(scene_path_));  // the operator's own choice
    for (const std::string& f : splitList(options_.scene_folders)) scene_folders_.push_back(f);
    scene_ = loadScene(scene_path_, library_, static_cast<uint64_t>(options_.seed));
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("~scene: ") + e.what());
  }
  try {
    sim_ = ape::sim::makeSceneSimulator(options_.urdf_path, simOptions(), scene_, library_,
                                        options_.seed != 0 ? options_.seed : scene_.seed);
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot build the simulator (~urdf '" + options_.urdf_path +
                             "', the scene's start cell): " + e.what());
  }

  rgb_pub_ = nh_.advertise<sensor_msgs::Image>("camera/rgb/image_raw", 2);
  info_pub_ = nh_.advertise<sensor_msgs::CameraInfo>("camera/rgb/camera_info", 2);
  depth_pub_ = nh_.advertise<sensor_msgs::Image>("camera/depth/image_raw", 2);
  depth_info_pub_ = nh_.advertise<sensor_msgs::CameraInfo>("camera/depth/camera_info", 2);
  points_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("camera/depth/points", 2);
  joints_pub_ = nh_.advertise<sensor_msgs::JointState>("joint_states", 10);
  truth_pub_ = nh_.advertise<active_pose_estimation::GroundTruth>("sim/ground_truth", 1, true);
  markers_pub_ = private_nh_.advertise<visualization_msgs::MarkerArray>("markers", 1, true);

  publishSceneTopics();
  renderAndPublish(ros::Time::now());

  move_srv_ = nh_.advertiseService("sim/move", &SimNode::onMove, this);
  reset_srv_ = nh_.advertiseService("sim/reset", &SimNode::onReset, this);
  if (options_.publish_rate_hz > 0.0)
    timer_ = nh_.createWallTimer(ros::WallDuration(1.0 / options_.publish_rate_hz),
                                 &SimNode::onTimer, this);
  const ape::sim::SensorProfile& sensor = options_.sensor_profile;
  const ape::CameraSpec& camera = options_.camera;
  ROS_INFO("sim_node: scene '%s' (target %s), camera over cell (%d, %d), %d x %d px, %.3f m up, "
           "tilt %.1f deg, yaw %.1f deg, sensor %s%s%s",
           scene_path_.c_str(), scene_.target.object.c_str(), sim_->cell().x, sim_->cell().y,
           camera.intrinsics.width, camera.intrinsics.height, camera.height_m, camera.tilt_deg,
           camera.yaw_deg, sensor.name.c_str(), sensor.depth_mode.empty() ? "" : " depth mode ",
           sensor.depth_mode.c_str());
}

SimNode::~SimNode() = default;

ape::sim::SimOptions SimNode::simOptions() const {
  ape::sim::SimOptions so;
  so.camera = options_.camera;
  so.sensor = options_.sensor_profile;
  so.arm_error = options_.arm_error;
  if (!std::isnan(options_.depth_noise_sigma_m))
    so.sensor.depth.constant_sigma_m = options_.depth_noise_sigma_m;
  if (!std::isnan(options_.colour_noise_sigma))
    so.sensor.colour.noise_sigma = options_.colour_noise_sigma;
  return so;
}

void SimNode::publishSceneTopics() {
  const ros::Time now = ros::Time::now();
  std_msgs::Header header;
  header.stamp = now;
  header.frame_id = options_.table_frame;
  truth_pub_.publish(toGroundTruth(scene_, library_, header));
  markers_pub_.publish(worldMarkers(sim_->world().description(), header));
  // world -> table is the identity: the table is the world of this simulation.
  std::vector<geometry_msgs::TransformStamped> statics = {
      toTransform(Eigen::Isometry3d::Identity(), options_.world_frame, options_.table_frame, now),
      toTransform(sim_->kinematics().tableTBase(), options_.table_frame, options_.base_frame, now)};
  static_tf_.sendTransform(statics);
}

std::string SimNode::allowedScenePath(const std::string& path) const {
  std::error_code ec;
  const std::filesystem::path real = std::filesystem::canonical(path, ec);
  if (ec) throw std::invalid_argument("scene: cannot resolve '" + path + "': " + ec.message());
  for (const std::string& folder : scene_folders_) {
    const std::filesystem::path f = std::filesystem::weakly_canonical(folder, ec);
    if (ec) continue;
    const auto mismatch = std::mismatch(f.begin(), f.end(), real.begin(), real.end());
    if (mismatch.first == f.end()) return real.string();
  }
  std::string list;
  for (const std::string& folder : scene_folders_) list += (list.empty() ? "" : ", ") + folder;
  throw std::invalid_argument("scene: '" + real.string() +
                              "' is outside the folders sim/reset loads from (" + list +
                              "; add one with ~scene_folders)");
}

void SimNode::renderAndPublish(const ros::Time& stamp) {
  frame_ = sim_->render();
  publishView(stamp);
}

void SimNode::publishView(const ros::Time& requested) {
  // Strictly increasing stamps, so that TF never sees two joint states at one time.
  ros::Time stamp = requested;
  if (!last_stamp_.isZero() && stamp <= last_stamp_) stamp = last_stamp_ + ros::Duration(0, 1000);
  last_stamp_ = stamp;
  // Joint states first: robot_state_publisher turns them into TF for this stamp while the
  // images travel.
  joints_pub_.publish(toJointState(sim_->kinematics().jointNames(), sim_->joints(), stamp));
  std_msgs::Header header;
  header.stamp = stamp;
  header.frame_id = options_.camera_frame;
  rgb_pub_.publish(toRgbImage(frame_, header));
  const sensor_msgs::CameraInfo info = toCameraInfo(frame_.K, header);
  info_pub_.publish(info);
  depth_pub_.publish(toDepthImage(frame_, header));
  depth_info_pub_.publish(info);  // one camera: the depth is registered to the colour image
  points_pub_.publish(toPointCloud(frame_, header));
}

bool SimNode::onMove(active_pose_estimation::Move::Request& req,
                     active_pose_estimation::Move::Response& res) {
  const ape::Cell2 from = sim_->cell();
  if (req.direction >= ape::kNumMoves) {
    std::ostringstream msg;
    msg << "direction " << int(req.direction)
        << " is not one of NORTH=0, EAST=1, SOUTH=2, WEST=3; staying at (" << from.x << ", "
        << from.y << ")";
    res.success = false;
    res.message = msg.str();
    res.cell_x = from.x;
    res.cell_y = from.y;
    ROS_WARN("sim/move refused: %s", res.message.c_str());
    return true;
  }
  const ape::sim::MoveResult result = sim_->moveToCell(ape::moveCell(from, req.direction));
  res.success = result.success;
  res.message = result.message;
  res.cell_x = sim_->cell().x;
  res.cell_y = sim_->cell().y;
  if (!result.success) {
    ROS_WARN("sim/move refused: %s", result.message.c_str());
    return true;
  }
  try {
    renderAndPublish(ros::Time::now());
  } catch (const std::exception& e) {
    res.success = false;
    res.message = std::string("moved, but publishing the new view failed: ") + e.what();
    ROS_ERROR("sim/move: %s", res.message.c_str());
  }
  return true;
}

bool SimNode::onReset(active_pose_estimation::Reset::Request& req,
                      active_pose_estimation::Reset::Response& res) {
  try {
    // An empty scene: the current one again, with the seed given or, for 0, a new seed drawn
    // from the start-up seed and the number of such resets (reproducible).
    const bool again = req.scene.empty();
    const std::string path =
        again ? scene_path_ : allowedScenePath(resolveScenePath(req.scene, packageDirectory()));
    uint64_t seed = req.seed;
    if (again && seed == 0)
      seed = ape::Rng::derive(options_.seed != 0 ? static_cast<uint64_t>(options_.seed)
                                                 : scene_.seed,
                              ++redraws_);
    ape::Scene scene = loadScene(path, library_, seed);
    // The simulator takes the scene or, on a throw, stays as it was.
    ape::sim::startScene(sim_.get(), scene, library_, seed != 0 ? seed : scene.seed);
    scene_ = std::move(scene);
    scene_path_ = path;
    publishSceneTopics();
    renderAndPublish(ros::Time::now());
    std::ostringstream msg;
    msg << "loaded '" << path << "' (target " << scene_.target.object << ", seed " << scene_.seed
        << "), camera over cell (" << sim_->cell().x << ", " << sim_->cell().y << ")";
    res.success = true;
    res.message = msg.str();
    ROS_INFO("sim/reset: %s", res.message.c_str());
  } catch (const std::exception& e) {
    res.success = false;
    res.message = e.what();
    ROS_WARN("sim/reset refused: %s", res.message.c_str());
  }
  return true;
}

void SimNode::onTimer(const ros::WallTimerEvent&) { publishView(ros::Time::now()); }

}  // namespace ape_nodes
