// Message conversions of the ROS layer (free functions, no node state).
//
// Frames: images and clouds are in the camera's REP 103 optical frame (z forward, x right,
// y down); ground truth and markers in the `table` frame (origin at the outer corner of grid
// cell (0, 0), x and y along the grid, z up). Units: metres, radians, pixels.
// The caller fills the header (frame_id and stamp) once and passes it to every conversion,
// so that all messages of one view share the same stamp.
#pragma once

#include <array>
#include <string>

#include <Eigen/Geometry>

#include <geometry_msgs/Pose.h>
#include <geometry_msgs/TransformStamped.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Header.h>
#include <visualization_msgs/MarkerArray.h>

#include "active_pose_estimation/GroundTruth.h"
#include "active_pose_estimation/core/camera.h"
#include "active_pose_estimation/core/object_library.h"
#include "active_pose_estimation/core/scene.h"
#include "active_pose_estimation/sim/panda.h"
#include "active_pose_estimation/sim/rgbd_camera.h"
#include "active_pose_estimation/sim/world.h"

namespace ape_nodes {

/// The frame's colour image: encoding rgb8, row-major, step = 3 * width.
/// Throws std::invalid_argument if frame.rgb does not hold 3 * width * height bytes.
sensor_msgs::Image toRgbImage(const ape::sim::RgbdFrame& frame, const std_msgs::Header& header);

/// The frame's depth image (REP 118): encoding 32FC1, metres along the optical z axis, NaN
/// where the ray hits nothing; step = 4 * width, host byte order (is_bigendian set to match).
/// Throws std::invalid_argument if frame.depth does not hold width * height values.
sensor_msgs::Image toDepthImage(const ape::sim::RgbdFrame& frame, const std_msgs::Header& header);

/// The frame's organised cloud: height x width points, fields x, y, z (FLOAT32, metres,
/// optical frame) at offsets 0, 4, 8 and rgb (FLOAT32 holding the packed 0x00RRGGBB bits,
/// PCL's PointXYZRGB convention) at offset 12; point_step 16, is_dense false, NaN x y z where
/// nothing is hit. Throws std::invalid_argument on inconsistent frame sizes.
sensor_msgs::PointCloud2 toPointCloud(const ape::sim::RgbdFrame& frame,
                                      const std_msgs::Header& header);

/// Pinhole camera info without distortion (distortion_model "plumb_bob", D = 0, R = I,
/// P = [K | 0]). The intrinsics use the pixel-corner convention of core/camera.h (pixel (u, v)
/// spans [u, u + 1)); ROS uses pixel centres, so cx, cy are shifted by -0.5 here.
sensor_msgs::CameraInfo toCameraInfo(const ape::Intrinsics& K, const std_msgs::Header& header);

/// Joint positions (radians) under the given names, velocities and efforts left empty.
sensor_msgs::JointState toJointState(const std::array<std::string, ape::sim::kPandaJoints>& names,
                                     const ape::sim::Joints& q, const ros::Time& stamp);

/// A transform `parent_frame` -> `child_frame`: child_frame's pose in parent_frame.
geometry_msgs::TransformStamped toTransform(const Eigen::Isometry3d& parent_T_child,
                                            const std::string& parent_frame,
                                            const std::string& child_frame, const ros::Time& stamp);

/// The target's true pose and voxels (header.frame_id should be `table`). The pose is the
/// object frame of perception::objectPose, the one pose/estimate uses; for a symmetric letter
/// several frames fit the same voxels, which are the authoritative cells.
active_pose_estimation::GroundTruth toGroundTruth(const ape::Scene& scene,
                                                  const ape::ObjectLibrary& library,
                                                  const std_msgs::Header& header);

/// rviz markers of a world in its `table` frame: a DELETEALL first (so a reset removes the
/// old scene), then the table top (namespace "table"), then one CUBE per box (namespace
/// "target", "distractor", "obstacle" or "box" by label), coloured as rendered.
visualization_msgs::MarkerArray worldMarkers(const ape::sim::WorldDescription& world,
                                             const std_msgs::Header& header);

}  // namespace ape_nodes
