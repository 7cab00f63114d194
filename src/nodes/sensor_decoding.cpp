#include "active_pose_estimation/nodes/sensor_decoding.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include <sensor_msgs/image_encodings.h>

namespace ape_nodes {

ape::Intrinsics intrinsicsFromCameraInfo(const sensor_msgs::CameraInfo& info) {
  auto fail = [](const std::string& why) { throw std::invalid_argument("CameraInfo: " + why); };
  if (info.width == 0 || info.height == 0) fail("width and height must be > 0");
  if (info.width > kMaxImageSidePx || info.height > kMaxImageSidePx)
    fail("width and height must be at most " + std::to_string(kMaxImageSidePx) + " px (" +
         std::to_string(info.width) + " x " + std::to_string(info.height) + ")");
  for (size_t i = 0; i < info.K.size(); ++i)
    if (!std::isfinite(info.K[i])) fail("K[" + std::to_string(i) + "] is not finite");
  if (!(info.K[0] > 0.0) || !(info.K[4] > 0.0)) fail("K[0] (fx) and K[4] (fy) must be > 0");
  // A principal point outside the image is a broken calibration (or a swapped K).
  if (!(info.K[2] >= -0.5 && info.K[2] <= info.width - 0.5))
    fail("K[2] (cx = " + std::to_string(info.K[2]) + ") must lie within the image");
  if (!(info.K[5] >= -0.5 && info.K[5] <= info.height - 0.5))
    fail("K[5] (cy = " + std::to_string(info.K[5]) + ") must lie within the image");
  ape::Intrinsics K;
  K.width = static_cast<int>(info.width);
  K.height = static_cast<int>(info.height);
  K.fx = info.K[0];
  K.fy = info.K[4];
  K.cx = info.K[2] + 0.5;  // pixel centres (ROS) -> pixel corners (core/camera.h)
  K.cy = info.K[5] + 0.5;
  K.validate();
  return K;
}

bool hasDistortion(const sensor_msgs::CameraInfo& info) {
  for (double d : info.D)
    if (d != 0.0) return true;
  return false;
}

std::vector<uint8_t> packedRgb(const sensor_msgs::Image& image) {
  namespace enc = sensor_msgs::image_encodings;
  const bool rgb = image.encoding == enc::RGB8, bgr = image.encoding == enc::BGR8;
  if (!rgb && !bgr)
    throw std::invalid_argument("image encoding '" + image.encoding +
                                "' is not supported (rgb8 or bgr8)");
  const size_t w = image.width, h = image.height;
  if (w == 0 || h == 0) throw std::invalid_argument("image is empty");
  if (w > kMaxImageSidePx || h > kMaxImageSidePx)
    throw std::invalid_argument("image of " + std::to_string(w) + " x " + std::to_string(h) +
                                " px is larger than " + std::to_string(kMaxImageSidePx) + " px");

  if (image.step < 3 * w || image.data.size() < image.step * h)
    throw std::invalid_argument("image data (" + std::to_string(image.data.size()) +
                                " bytes, step " + std::to_string(image.step) +
                                ") too short for " + std::to_string(w) + " x " +
                                std::to_string(h) + " px");
  std::vector<uint8_t> out(w * h * 3);
  for (size_t v = 0; v < h; ++v) {
    const uint8_t* row = image.data.data() + v * image.step;
    uint8_t* dst = out.data() + v * w * 3;
    if (rgb) {
      std::memcpy(dst, row, w * 3);
    } else {
      for (size_t u = 0; u < w; ++u) {
        dst[3 * u] = row[3 * u + 2];
        dst[3 * u + 1] = row[3 * u + 1];
        dst[3 * u + 2] = row[3 * u];
      }
    }
  }
  return out;
}

CloudArrays cloudArrays(const sensor_msgs::PointCloud2& cloud) {
  int ox = -1, oy = -1, oz = -1, orgb = -1;
  for (const auto& f : cloud.fields) {
    const bool f32 = f.datatype == sensor_msgs::PointField::FLOAT32 && f.count == 1;
    if (f.name == "x" && f32) ox = static_cast<int>(f.offset);
    if (f.name == "y" && f32) oy = static_cast<int>(f.offset);
    if (f.name == "z" && f32) oz = static_cast<int>(f.offset);
    if ((f.name == "rgb" || f.name == "rgba") &&
        (f32 || f.datatype == sensor_msgs::PointField::UINT32))
      orgb = static_cast<int>(f.offset);
  }
  if (ox < 0 || oy < 0 || oz < 0 || orgb < 0)
    throw std::invalid_argument("PointCloud2 needs FLOAT32 fields x, y, z and a packed rgb");
  if (cloud.is_bigendian)
    throw std::invalid_argument("PointCloud2: big-endian data is not supported");
  const size_t n = static_cast<size_t>(cloud.width) * cloud.height;
  const size_t step = cloud.point_step;
  const size_t max_offset = static_cast<size_t>(std::max({ox, oy, oz, orgb})) + 4;
  if (step < max_offset || cloud.row_step < step * cloud.width ||
      cloud.data.size() < static_cast<size_t>(cloud.row_step) * cloud.height)
    throw std::invalid_argument("PointCloud2: data shorter than its width, height and steps");
  CloudArrays out;
  out.points.resize(n);
  out.rgb.resize(n);
  size_t k = 0;
  for (size_t r = 0; r < cloud.height; ++r) {
    const uint8_t* row = cloud.data.data() + r * cloud.row_step;
    for (size_t c = 0; c < cloud.width; ++c, ++k) {
      const uint8_t* p = row + c * step;
      float x, y, z;
      std::memcpy(&x, p + ox, 4);
      std::memcpy(&y, p + oy, 4);
      std::memcpy(&z, p + oz, 4);
      out.points[k] = Eigen::Vector3f(x, y, z);
      uint32_t rgb;
      std::memcpy(&rgb, p + orgb, 4);
      out.rgb[k] = rgb & 0x00FFFFFFu;
    }
  }
  return out;
}

uint64_t viewHash(const std::vector<uint8_t>& data) {
  // FNV-1a over the size and at most 64 Ki bytes spread over the data: enough to tell a
  // re-published copy (identical bytes) from a new view, cheap for a 10 MB cloud.
  uint64_t h = 1469598103934665603ull;
  auto mix = [&h](uint64_t b) {
    h ^= b;
    h *= 1099511628211ull;
  };
  const size_t n = data.size();
  for (int k = 0; k < 8; ++k) mix((n >> (8 * k)) & 0xff);
  const size_t stride = std::max<size_t>(1, n / 65536);
  for (size_t i = 0; i < n; i += stride) mix(data[i]);
  return h == 0 ? 1 : h;  // 0 means "no view"
}

}  // namespace ape_nodes
