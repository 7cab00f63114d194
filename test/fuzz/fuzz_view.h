// The camera of the image and cloud targets, from the first kViewHeaderBytes of the input
// (the rest is the serialised message): intrinsics, the cell the camera is over, its height
// and a tilt. So the fuzzer varies the view as well as the message, as tf and the camera
// info do for a node. The configuration's grid is used.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "active_pose_estimation/core/camera.h"
#include "active_pose_estimation/core/grid.h"

namespace ape_fuzz {

constexpr size_t kViewHeaderBytes = 8;

// The values an observation may report for a cell or a voxel (never kCandidate).
inline bool isReportedValue(ape::CellValue v) {
  return v == ape::CellValue::kEmpty || v == ape::CellValue::kObject ||
         v == ape::CellValue::kOtherObject;
}

struct FuzzView {
  ape::Intrinsics K;
  Eigen::Isometry3d camera_pose = Eigen::Isometry3d::Identity();
  bool binary = false;  // the image target: the binary detector instead of the grid kind
};

//   byte 0, 1: image width, height - 1 (mod max_px)    byte 2: field of view 10 + b deg (mod 150)
//   byte 3, 4: the cell under the camera (mod the grid)  byte 5: height 0.05 m + b * 2 mm
//   byte 6: tilt about the table x axis, (b - 128) * 90 / 128 deg   byte 7: bit 0 binary,
//   bits 1..7: tilt about the table y axis, (b / 2 - 64) * 90 / 64 deg (up to a camera
//   looking sideways: rays that meet the table far away, or never)
inline FuzzView decodeView(const uint8_t* h, const ape::GridSpec& grid, int max_px) {
  FuzzView v;
  const int w = 1 + h[0] % max_px, ht = 1 + h[1] % max_px;
  const double fov_deg = 10.0 + h[2] % 150;
  v.K = ape::Intrinsics::fromFieldOfView(w, ht, fov_deg * M_PI / 180.0);
  const ape::Cell2 cell{h[3] % grid.width, h[4] % grid.height};
  ape::CameraSpec down;
  down.height_m = 0.05 + 0.002 * h[5];
  v.camera_pose = ape::cameraPoseOverCell(grid, cell, down);
  const double rx = (h[6] - 128) * 90.0 / 128.0 * M_PI / 180.0;
  const double ry = ((h[7] >> 1) - 64) * 90.0 / 64.0 * M_PI / 180.0;
  v.camera_pose.linear() = (Eigen::AngleAxisd(rx, Eigen::Vector3d::UnitX()) *
                            Eigen::AngleAxisd(ry, Eigen::Vector3d::UnitY()))
                               .toRotationMatrix() *
                           v.camera_pose.linear();
  v.binary = h[7] & 1;
  return v;
}

// The inverse of decodeView for the seed generator: bytes for a camera straight down.
inline void encodeView(int w, int h, int fov_deg, ape::Cell2 cell, double height_m, bool binary,
                       uint8_t* out) {
  out[0] = static_cast<uint8_t>(w - 1);
  out[1] = static_cast<uint8_t>(h - 1);
  out[2] = static_cast<uint8_t>(fov_deg - 10);
  out[3] = static_cast<uint8_t>(cell.x);
  out[4] = static_cast<uint8_t>(cell.y);
  out[5] = static_cast<uint8_t>(std::lround((height_m - 0.05) / 0.002));
  out[6] = 128;
  out[7] = static_cast<uint8_t>((64 << 1) | (binary ? 1 : 0));
}

}  // namespace ape_fuzz
