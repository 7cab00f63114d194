#include "active_pose_estimation/nodes/conversions.h"

#include "active_pose_estimation/perception/perception.h"

#include <cstring>
#include <stdexcept>
#include <string>

#include <sensor_msgs/image_encodings.h>
#include <tf2_eigen/tf2_eigen.h>

namespace ape_nodes {
namespace {

bool hostIsBigEndian() {
  const uint16_t one = 1;
  uint8_t first = 0;
  std::memcpy(&first, &one, 1);
  return first == 0;
}

std::size_t pixelCount(const ape::sim::RgbdFrame& frame) {
  if (frame.K.width <= 0 || frame.K.height <= 0)
    throw std::invalid_argument("RgbdFrame.K: width and height must be > 0");
  return static_cast<std::size_t>(frame.K.width) * static_cast<std::size_t>(frame.K.height);
}

void checkSize(std::size_t actual, std::size_t expected, const char* field) {
  if (actual != expected)
    throw std::invalid_argument(std::string("RgbdFrame.") + field + ": holds " +
                                std::to_string(actual) + " values, expected " +
                                std::to_string(expected));
}

std_msgs::ColorRGBA colour(const Eigen::Vector3f& rgb, float alpha) {
  std_msgs::ColorRGBA c;
  c.r = rgb.x();
  c.g = rgb.y();
  c.b = rgb.z();
  c.a = alpha;
  return c;
}

const char* labelNamespace(int label) {
  switch (label) {
    case ape::sim::kLabelTarget: return "target";
    case ape::sim::kLabelDistractor: return "distractor";
    case ape::sim::kLabelObstacle: return "obstacle";
    default: return "box";
  }
}

}  // namespace

sensor_msgs::Image toRgbImage(const ape::sim::RgbdFrame& frame, const std_msgs::Header& header) {
  const std::size_t n = pixelCount(frame);
  checkSize(frame.rgb.size(), 3 * n, "rgb");
  sensor_msgs::Image img;
  img.header = header;
  img.height = static_cast<uint32_t>(frame.K.height);
  img.width = static_cast<uint32_t>(frame.K.width);
  img.encoding = sensor_msgs::image_encodings::RGB8;
  img.is_bigendian = 0;
  img.step = 3 * img.width;
  img.data = frame.rgb;
  return img;
}

sensor_msgs::Image toDepthImage(const ape::sim::RgbdFrame& frame, const std_msgs::Header& header) {
  const std::size_t n = pixelCount(frame);
  checkSize(frame.depth.size(), n, "depth");
  sensor_msgs::Image img;
  img.header = header;
  img.height = static_cast<uint32_t>(frame.K.height);
  img.width = static_cast<uint32_t>(frame.K.width);
  img.encoding = sensor_msgs::image_encodings::TYPE_32FC1;
  img.is_bigendian = hostIsBigEndian() ? 1 : 0;
  img.step = static_cast<uint32_t>(sizeof(float)) * img.width;
  img.data.resize(n * sizeof(float));
  std::memcpy(img.data.data(), frame.depth.data(), n * sizeof(float));
  return img;
}

sensor_msgs::PointCloud2 toPointCloud(const ape::sim::RgbdFrame& frame,
                                      const std_msgs::Header& header) {
  const std::size_t n = pixelCount(frame);
  checkSize(frame.points.size(), n, "points");
  checkSize(frame.point_rgb.size(), n, "point_rgb");
  sensor_msgs::PointCloud2 cloud;
  cloud.header = header;
  cloud.height = static_cast<uint32_t>(frame.K.height);
  cloud.width = static_cast<uint32_t>(frame.K.width);
  const char* names[4] = {"x", "y", "z", "rgb"};
  for (uint32_t f = 0; f < 4; ++f) {
    sensor_msgs::PointField field;
    field.name = names[f];
    field.offset = 4 * f;
    field.datatype = sensor_msgs::PointField::FLOAT32;
    field.count = 1;
    cloud.fields.push_back(field);
  }
  cloud.is_bigendian = hostIsBigEndian();
  cloud.point_step = 16;
  cloud.row_step = cloud.point_step * cloud.width;
  cloud.is_dense = false;
  cloud.data.resize(n * cloud.point_step);
  uint8_t* out = cloud.data.data();
  for (std::size_t p = 0; p < n; ++p, out += cloud.point_step) {
    const float xyz[3] = {frame.points[p].x(), frame.points[p].y(), frame.points[p].z()};
    std::memcpy(out, xyz, sizeof(xyz));
    std::memcpy(out + 12, &frame.point_rgb[p], sizeof(uint32_t));  // bits of a float, as PCL
  }
  return cloud;
}

sensor_msgs::CameraInfo toCameraInfo(const ape::Intrinsics& K, const std_msgs::Header& header) {
  sensor_msgs::CameraInfo info;
  info.header = header;
  info.width = static_cast<uint32_t>(K.width);
  info.height = static_cast<uint32_t>(K.height);
  info.distortion_model = "plumb_bob";
  info.D.assign(5, 0.0);
  const double cx = K.cx - 0.5, cy = K.cy - 0.5;  // pixel corners -> pixel centres
  info.K = {K.fx, 0.0, cx, 0.0, K.fy, cy, 0.0, 0.0, 1.0};
  info.R = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
  info.P = {K.fx, 0.0, cx, 0.0, 0.0, K.fy, cy, 0.0, 0.0, 0.0, 1.0, 0.0};
  return info;
}

sensor_msgs::JointState toJointState(const std::array<std::string, ape::sim::kPandaJoints>& names,
                                     const ape::sim::Joints& q, const ros::Time& stamp) {
  sensor_msgs::JointState js;
  js.header.stamp = stamp;
  js.name.assign(names.begin(), names.end());
  js.position.assign(q.data(), q.data() + q.size());
  return js;
}

geometry_msgs::TransformStamped toTransform(const Eigen::Isometry3d& parent_T_child,
                                            const std::string& parent_frame,
                                            const std::string& child_frame,
                                            const ros::Time& stamp) {
  geometry_msgs::TransformStamped t = tf2::eigenToTransform(parent_T_child);
  t.header.frame_id = parent_frame;
  t.header.stamp = stamp;
  t.child_frame_id = child_frame;
  return t;
}

active_pose_estimation::GroundTruth toGroundTruth(const ape::Scene& scene,
                                                  const ape::ObjectLibrary& library,
                                                  const std_msgs::Header& header) {
  active_pose_estimation::GroundTruth gt;
  gt.header = header;
  gt.object = scene.target.object;
  gt.anchor_x = scene.target.anchor.x;
  gt.anchor_y = scene.target.anchor.y;
  gt.orientation = static_cast<uint8_t>(scene.target.orientation);
  // The object frame the estimator reports too (perception::objectPose).
  gt.pose = tf2::toMsg(ape::perception::objectPose(scene.target, library, scene.grid.cell_size_m));
  for (const ape::Cell3& v : scene.target.voxels(library)) {
    gt.voxel_x.push_back(v.x);
    gt.voxel_y.push_back(v.y);
    gt.voxel_z.push_back(v.z);
  }
  return gt;
}

visualization_msgs::MarkerArray worldMarkers(const ape::sim::WorldDescription& world,
                                             const std_msgs::Header& header) {
  visualization_msgs::MarkerArray array;
  visualization_msgs::Marker clear;
  clear.header = header;
  clear.action = visualization_msgs::Marker::DELETEALL;
  array.markers.push_back(clear);

  visualization_msgs::Marker table;
  table.header = header;
  table.ns = "table";
  table.id = 0;
  table.type = visualization_msgs::Marker::CUBE;
  table.action = visualization_msgs::Marker::ADD;
  table.pose.position.x = world.table_center_xy_m.x();
  table.pose.position.y = world.table_center_xy_m.y();
  table.pose.position.z = -0.5 * world.table_thickness_m;
  table.pose.orientation.w = 1.0;
  table.scale.x = world.table_size_x_m;
  table.scale.y = world.table_size_y_m;
  table.scale.z = world.table_thickness_m;
  table.color = colour(world.table_rgb, 1.0f);
  array.markers.push_back(table);

  int id = 0;
  for (const ape::sim::Box& box : world.boxes) {
    visualization_msgs::Marker m;
    m.header = header;
    m.ns = labelNamespace(box.label);
    m.id = id++;
    m.type = visualization_msgs::Marker::CUBE;
    m.action = visualization_msgs::Marker::ADD;
    m.pose.position.x = box.center_m.x();
    m.pose.position.y = box.center_m.y();
    m.pose.position.z = box.center_m.z();
    m.pose.orientation.w = 1.0;
    // Slightly smaller than the cell, so that neighbouring cubes stay distinguishable.
    m.scale.x = 2.0 * box.half_extents_m.x() * 0.96;
    m.scale.y = 2.0 * box.half_extents_m.y() * 0.96;
    m.scale.z = 2.0 * box.half_extents_m.z() * 0.96;
    m.color = colour(box.rgb, 1.0f);
    array.markers.push_back(m);
  }
  return array;
}

}  // namespace ape_nodes
