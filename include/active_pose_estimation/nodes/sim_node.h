// sim_node: the ROS face of the ROS-free simulator (ape::sim::Simulator).
//
// Publishes (names relative to the node's namespace, ~ = private):
//   camera/rgb/image_raw      sensor_msgs/Image rgb8, frame camera_optical_frame
//   camera/rgb/camera_info    sensor_msgs/CameraInfo, same stamp
//   camera/depth/image_raw    sensor_msgs/Image 32FC1, metres along optical z, NaN = no return
//                              (REP 118), registered to the colour image
//   camera/depth/camera_info  sensor_msgs/CameraInfo, the colour camera's (same stamp)
//   camera/depth/points       sensor_msgs/PointCloud2 x y z rgb, organised, optical frame,
//                              NaN for misses
//   joint_states              sensor_msgs/JointState panda_joint1..7 (robot_state_publisher
//                              turns them into the arm's TF, camera frames included)
//   sim/ground_truth          active_pose_estimation/GroundTruth, latched, frame table
//   ~markers                  visualization_msgs/MarkerArray, latched, frame table
//   /tf_static                world -> table (identity: the table frame is the world here)
//                              and table -> panda_link0 (the base pose of doc/design.md section 1)
// Services:
//   sim/move   active_pose_estimation/Move: one cell NORTH/EAST/SOUTH/WEST. A refused move
//              (bad direction, off the grid, out of reach) changes nothing. A successful one
//              answers after joint_states and then the new frames are published, all with
//              one stamp taken after the move.
//   sim/reset  active_pose_estimation/Reset: load a scene (a name of config/scenes/, or a path
//              under the package's scenes, the start-up scene's folder or ~scene_folders), or,
//              with an empty scene, the current one again (seed 0: a new seed, drawn from the
//              start-up seed and the count of such resets). An invalid scene answers
//              success = false with the validation message and keeps the old one.
// Every 1 / ~publish_rate_hz seconds the latest frames are re-published with a fresh stamp
// (and joint_states with the same stamp), so that late subscribers get data and TF at each
// image stamp exists.
//
// Parameters (private, read once at start-up, checked; a bad one throws std::invalid_argument
// naming it):
//   ~scene (string, "flat_l")        scene YAML path, or a name of config/scenes/<name>.yaml
//   ~objects (string, <pkg>/config/objects.yaml)  object library
//   ~urdf (string, <pkg>/urdf/panda.urdf)         plain URDF of the Panda with the camera
//   ~seed (int >= 0, 0)               0: the scene's own seed; else redraws the scene's random
//                                     fields and the camera noise from it
//   ~config (string, <pkg>/config/ape.yaml)  the configuration whose `camera` section the
//                                    simulated camera is: resolution, field of view, height,
//                                    tilt and yaw (the estimators' own file, so that both
//                                    agree unless a parameter below says otherwise)
//   ~image_width_px, ~image_height_px (int, 0)  override the section's resolution; 0: its own
//   ~fov_x_deg (double, 0)           overrides its horizontal field of view; 0: its own
//   ~camera_tilt_deg, ~camera_yaw_deg (double, unset)  override its tilt and yaw
//   ~sensor (string, "ideal")        sensor profile: a name of config/sensors/<name>.yaml
//                                    (ideal, d405, d435) or a profile file's path
//   ~arm_error (bool, false)         the profile's arm errors: TF reports the camera off its
//                                    true pose by a hand-eye error per reset and a
//                                    repeatability error per move
//   ~depth_noise_sigma_m (double >= 0, the profile's)  replaces the constant Gaussian depth
//                                    noise of a profile without a stereo model
//   ~colour_noise_sigma (double >= 0, the profile's)   replaces the profile's colour pixel
//                                    noise on the [0, 1] scale
//   ~publish_rate_hz (double >= 0, 2.0)         re-publication rate; 0 disables it
//   ~world_frame ("world"), ~table_frame ("table"), ~base_frame ("panda_link0"),
//   ~camera_frame ("camera_optical_frame")      TF frame names
//   ~scene_folders (string, "")       ':'-separated further folders sim/reset may load from
//
// Threading: all callbacks run on the single ros::spin() thread; no locking.
#pragma once

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <ros/ros.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include "active_pose_estimation/Move.h"
#include "active_pose_estimation/Reset.h"
#include "active_pose_estimation/core/object_library.h"
#include "active_pose_estimation/core/scene.h"
#include "active_pose_estimation/sim/simulator.h"

namespace ape_nodes {

struct SimNodeOptions {
  std::string scene = "flat_l";
  std::string objects_path;  ///< empty: <package>/config/objects.yaml
  std::string urdf_path;     ///< empty: <package>/urdf/panda.urdf
  int seed = 0;
  std::string config_path;   ///< empty: <package>/config/ape.yaml
  int image_width_px = 0;    ///< 0: the configuration's camera.width_px
  int image_height_px = 0;   ///< 0: its camera.height_px
  double fov_x_deg = 0.0;    ///< 0: its camera.fov_x_deg
  double camera_tilt_deg = std::nan("");  ///< NaN: its camera.tilt_deg
  double camera_yaw_deg = std::nan("");   ///< NaN: its camera.yaw_deg
  ape::CameraSpec camera;    ///< the configuration's camera with the overrides, by load()
  std::string sensor = "ideal";
  ape::sim::SensorProfile sensor_profile;  ///< loaded from `sensor` by load()
  bool arm_error = false;
  double depth_noise_sigma_m = std::nan("");  ///< NaN: the profile's
  double colour_noise_sigma = std::nan("");   ///< NaN: the profile's
  double publish_rate_hz = 2.0;
  std::string world_frame = "world";
  std::string table_frame = "table";
  std::string base_frame = "panda_link0";
  std::string camera_frame = "camera_optical_frame";
  std::string scene_folders;  ///< ':'-separated folders sim/reset may load scenes from

  /// Reads the private parameters over the defaults, fills the package paths and validates.
  /// Throws std::invalid_argument naming the parameter (wrong type or bad value).
  static SimNodeOptions load(const ros::NodeHandle& private_nh);
  void validate() const;
};

/// A scene argument resolved against the package: an existing path as is, else
/// <package_dir>/config/scenes/<name>.yaml (".yaml" appended unless present).
std::string resolveScenePath(const std::string& scene, const std::string& package_dir);

/// Loads a scene; seed != 0 overrides the file's `seed` (and so its random fields).
/// Throws std::runtime_error "<file>: <field>: <problem>" as ape::loadSceneFile.
ape::Scene loadScene(const std::string& path, const ape::ObjectLibrary& library, uint64_t seed);

class SimNode {
 public:
  /// `nh`: the namespace of the topics and services; `private_nh`: "~". Throws
  /// std::invalid_argument / std::runtime_error with one clear message for a bad parameter,
  /// a missing file, an invalid scene or an unreachable start cell.
  SimNode(ros::NodeHandle nh, ros::NodeHandle private_nh);
  ~SimNode();

  const SimNodeOptions& options() const { return options_; }

 private:
  bool onMove(active_pose_estimation::Move::Request& req,
              active_pose_estimation::Move::Response& res);
  bool onReset(active_pose_estimation::Reset::Request& req,
               active_pose_estimation::Reset::Response& res);
  void onTimer(const ros::WallTimerEvent& event);

  /// The simulator's camera and noise from the parameters (scene_ gives the footprint's cell
  /// size; sim::makeSceneSimulator and sim::startScene the rest).
  ape::sim::SimOptions simOptions() const;
  /// Renders the current view and publishes joint_states then the frames, stamped `stamp`.
  void renderAndPublish(const ros::Time& stamp);
  /// Publishes the stored frame (and joint_states) again with `stamp`.
  void publishView(const ros::Time& stamp);
  void publishSceneTopics();  ///< ground truth, markers, static TF

  SimNodeOptions options_;
  ros::NodeHandle nh_, private_nh_;
  ape::ObjectLibrary library_;
  ape::Scene scene_;
  std::string scene_path_;                  ///< the file scene_ came from
  std::vector<std::string> scene_folders_;  ///< where sim/reset may load scenes from
  uint64_t redraws_ = 0;                    ///< sim/reset calls that drew a new seed
  std::unique_ptr<ape::sim::Simulator> sim_;
  ape::sim::RgbdFrame frame_;  ///< the latest rendering of the current view

  /// `path` if it lies under one of scene_folders_ (symbolic links resolved); else throws
  /// std::invalid_argument saying so.
  std::string allowedScenePath(const std::string& path) const;

  ros::Publisher rgb_pub_, info_pub_, depth_pub_, depth_info_pub_, points_pub_, joints_pub_,
      truth_pub_, markers_pub_;
  ros::ServiceServer move_srv_, reset_srv_;
  ros::WallTimer timer_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
  ros::Time last_stamp_;  ///< stamp of the latest publication (strictly increasing)
};

}  // namespace ape_nodes
