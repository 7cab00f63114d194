// Where the camera is: TF look-ups at a message's stamp, the grid cell under the camera, and
// Eigen poses as geometry_msgs.
//
// Frames: `table` (origin at the outer corner of cell (0, 0), x and y along the grid, z up);
// the camera's REP 103 optical frame. Units: metres, seconds.
#pragma once

#include <string>

#include <Eigen/Geometry>

#include <geometry_msgs/Pose.h>
#include <std_msgs/Header.h>
#include <tf2_ros/buffer.h>

#include "active_pose_estimation/core/grid.h"
#include "active_pose_estimation/core/grid_moves.h"

namespace ape_nodes {

/// `source` in `target` at `stamp` (e.g. the camera pose in the table frame at an image's
/// stamp), polling the buffer every 0.5 ms up to `timeout_s` (tf2's own wait polls coarser,
/// which would add ~5 ms to every step). False, with the reason in *error, when it does not
/// arrive in time.
bool waitForPose(const tf2_ros::Buffer& buffer, const std::string& target,
                 const std::string& source, const ros::Time& stamp, double timeout_s,
                 Eigen::Isometry3d* pose, std::string* error);

/// Where the camera was for a message from it: its pose in `table_frame` at the header's
/// stamp and the cell under it (cameraCell()). False, after a throttled warning naming `who`,
/// when TF does not arrive within `timeout_s` or the camera is not over the grid or near it.
bool cameraViewAt(const tf2_ros::Buffer& buffer, const std::string& table_frame,
                  const std_msgs::Header& header, double timeout_s, const ape::GridSpec& grid,
                  const char* who, Eigen::Isometry3d* pose, ape::Cell2* cell);

/// The camera's cell under a camera pose (table frame): the cell containing the optical
/// centre's (x, y), on the grid or up to CameraCells::kMaxMargin cells beyond its edges (a
/// tilted camera looks at the edge's cells from there); false when farther or not finite.
bool cameraCell(const ape::GridSpec& grid, const Eigen::Isometry3d& table_T_camera,
                ape::Cell2* cell);

/// An Eigen pose as a geometry_msgs pose.
geometry_msgs::Pose toPoseMsg(const Eigen::Isometry3d& pose);

}  // namespace ape_nodes
