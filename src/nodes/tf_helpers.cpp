#include "active_pose_estimation/nodes/tf_helpers.h"

#include <cmath>
#include <optional>
#include <string>

#include <ros/console.h>
#include <tf2_eigen/tf2_eigen.h>

namespace ape_nodes {

bool waitForPose(const tf2_ros::Buffer& buffer, const std::string& target,
                 const std::string& source, const ros::Time& stamp, double timeout_s,
                 Eigen::Isometry3d* pose, std::string* error) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout_s);
  std::string why;
  // canTransform appends its reason to `why` on every call: keep only the last one.
  while (why.clear(), !buffer.canTransform(target, source, stamp, &why)) {
    if (ros::WallTime::now() >= end || !ros::ok()) {

      if (error) *error = why;
      return false;
    }
    ros::WallDuration(0.0005).sleep();
  }
  try {
    *pose = tf2::transformToEigen(buffer.lookupTransform(target, source, stamp));
  } catch (const tf2::TransformException& e) {
    if (error) *error = e.what();
    return false;
  }
  return true;
}

bool cameraViewAt(const tf2_ros::Buffer& buffer, const std::string& table_frame,
                  const std_msgs::Header& header, double timeout_s, const ape::GridSpec& grid,
                  const char* who, Eigen::Isometry3d* pose, ape::Cell2* cell) {
  std::string error;
  if (!waitForPose(buffer, table_frame, header.frame_id, header.stamp, timeout_s, pose, &error)) {
    ROS_WARN_THROTTLE(5.0, "%s: no TF %s -> '%s' at the message's stamp, skipped: %s", who,
                      table_frame.c_str(), header.frame_id.c_str(), error.c_str());
    return false;
  }
  if (!cameraCell(grid, *pose, cell)) {
    ROS_WARN_THROTTLE(5.0, "%s: the camera is not over the grid or near it, skipped", who);
    return false;
  }
  return true;
}

bool cameraCell(const ape::GridSpec& grid, const Eigen::Isometry3d& table_T_camera,
                ape::Cell2* cell) {
  const Eigen::Vector3d p = table_T_camera.translation();
  const double fx = std::floor(p.x() / grid.cell_size_m), fy = std::floor(p.y() / grid.cell_size_m);
  if (!(std::abs(fx) < 1e6 && std::abs(fy) < 1e6)) return false;  // NaN too
  const ape::Cell2 c{static_cast<int>(fx), static_cast<int>(fy)};
  if (!ape::CameraCells::nearGrid(grid, c)) return false;
  *cell = c;
  return true;
}

geometry_msgs::Pose toPoseMsg(const Eigen::Isometry3d& pose) {
  geometry_msgs::Pose p;
  p.position.x = pose.translation().x();
  p.position.y = pose.translation().y();
  p.position.z = pose.translation().z();
  const Eigen::Quaterniond q(pose.rotation());
  p.orientation.x = q.x();
  p.orientation.y = q.y();
  p.orientation.z = q.z();
  p.orientation.w = q.w();
  return p;
}

}  // namespace ape_nodes
