// The estimators' sensor messages decoded into the ROS-free perception views: camera_info ->
// intrinsics, Image -> packed rgb8, PointCloud2 -> point and colour arrays, and the hash that
// tells a re-published copy from a new view. What a malformed message on the wire reaches
// first: every decoder refuses it with a message naming the field (the fuzzing surface:
// test/fuzz/fuzz_image.cpp, fuzz_cloud.cpp).
//
// Frames: images and clouds are in the camera's REP 103 optical frame (z forward, x right,
// y down). Units: metres, pixels.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>

#include "active_pose_estimation/core/camera.h"

namespace ape_nodes {

/// The largest image side accepted from a CameraInfo or an image (a guard against sizes that
/// overflow int or allocate gigabytes, not a limit of the models).
constexpr uint32_t kMaxImageSidePx = 16384;

/// The intrinsics (pixel-corner convention of core/camera.h) of a ROS CameraInfo (pixel
/// centres): cx, cy get +0.5, undoing toCameraInfo. Throws std::invalid_argument naming the
/// field for a zero or too large size (kMaxImageSidePx), a K with NaN or infinities,
/// non-positive focal lengths, or a principal point outside the image.
ape::Intrinsics intrinsicsFromCameraInfo(const sensor_msgs::CameraInfo& info);

/// Whether the CameraInfo names any non-zero distortion coefficient: the models assume a
/// rectified image (README "Using it on a robot").
bool hasDistortion(const sensor_msgs::CameraInfo& info);

/// The image as tightly packed rgb8 bytes (width * height * 3), from rgb8 or bgr8 with any
/// row step. Throws std::invalid_argument naming the encoding or the size problem.
std::vector<uint8_t> packedRgb(const sensor_msgs::Image& image);

/// A PointCloud2 with FLOAT32 x, y, z and a packed rgb (FLOAT32 or UINT32 bits 0x00RRGGBB)
/// as arrays for the perception views; NaN points are kept. Throws std::invalid_argument
/// when a field is missing or the data is shorter than width * height * point_step.
struct CloudArrays {
  std::vector<Eigen::Vector3f> points;  ///< optical frame, metres
  std::vector<uint32_t> rgb;            ///< 0x00RRGGBB
};
CloudArrays cloudArrays(const sensor_msgs::PointCloud2& cloud);

/// A hash of a view's data that tells a re-published copy (the same bytes) from a new view;
/// never 0.
uint64_t viewHash(const std::vector<uint8_t>& data);

}  // namespace ape_nodes
