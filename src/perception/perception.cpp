// Colour classification (OpenCV HSV), the grid observation of an RGB image and the 3D voxel
// observation of a point cloud (doc/design.md section 3). ICP lives in icp.cpp (PCL), the object frames in
// object_geometry.cpp.
#include "active_pose_estimation/perception/perception.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace ape {
namespace perception {

// ---------------------------------------------------------------- colours

namespace {

PixelClass classifyHsv(float h_deg, float s, float v, const ColourClasses& c) {
  if (s >= c.min_saturation) {
    double d = std::fmod(std::abs(h_deg - c.target_hue_deg), 360.0);
    d = std::min(d, 360.0 - d);
    return d <= c.target_hue_tolerance_deg ? PixelClass::kTarget : PixelClass::kOther;
  }
  return v < c.max_table_value_drop ? PixelClass::kOther : PixelClass::kTable;
}

// Divides *rgbf (one row, float RGB in [0, 1]) by its reference white (ColourClasses);
// false when there is no usable reference and nothing changed.
bool normaliseIllumination(const cv::Mat& hsv, const ColourClasses& c, cv::Mat* rgbf) {
  const int n = rgbf->cols;
  const cv::Vec3f* h = hsv.ptr<cv::Vec3f>(0);
  std::vector<std::pair<float, int>> grey;  // (value, pixel) of the unsaturated, lit pixels
  grey.reserve(n);
  for (int i = 0; i < n; ++i)
    if (h[i][1] < c.min_saturation && h[i][2] > 0.0f) grey.emplace_back(h[i][2], i);
  const size_t top = grey.size() / 10;
  if (top == 0 || grey.size() * 100 < static_cast<size_t>(n)) return false;
  std::nth_element(grey.begin(), grey.begin() + (top - 1), grey.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  cv::Vec3d reference(0, 0, 0);
  cv::Vec3f* px = rgbf->ptr<cv::Vec3f>(0);
  for (size_t k = 0; k < top; ++k) {
    const cv::Vec3f& q = px[grey[k].second];
    reference += cv::Vec3d(q[0], q[1], q[2]);
  }
  reference /= static_cast<double>(top);
  const double value = std::max({reference[0], reference[1], reference[2]});
  if (!(value >= c.min_reference_value) || !(std::min({reference[0], reference[1], reference[2]}) > 0.0))
    return false;
  const cv::Vec3f gain(static_cast<float>(1.0 / reference[0]), static_cast<float>(1.0 / reference[1]),
                       static_cast<float>(1.0 / reference[2]));
  for (int i = 0; i < n; ++i)
    for (int ch = 0; ch < 3; ++ch) px[i][ch] = std::min(1.0f, px[i][ch] * gain[ch]);
  return true;
}

}  // namespace

std::vector<PixelClass> classifyPixels(const uint8_t* rgb, size_t n, const ColourClasses& c) {
  std::vector<PixelClass> out(n, PixelClass::kTable);
  if (n == 0) return out;
  if (!rgb) throw std::invalid_argument("classifyPixels: null pixel data");
  // One row of n pixels; float HSV: H in [0, 360) degrees, S and V in [0, 1].
  const cv::Mat rgb8(1, static_cast<int>(n), CV_8UC3, const_cast<uint8_t*>(rgb));
  cv::Mat rgbf, hsv;
  rgb8.convertTo(rgbf, CV_32FC3, 1.0 / 255.0);
  cv::cvtColor(rgbf, hsv, cv::COLOR_RGB2HSV);
  if (c.normalise_illumination && normaliseIllumination(hsv, c, &rgbf))
    cv::cvtColor(rgbf, hsv, cv::COLOR_RGB2HSV);
  const cv::Vec3f* p = hsv.ptr<cv::Vec3f>(0);
  for (size_t i = 0; i < n; ++i) out[i] = classifyHsv(p[i][0], p[i][1], p[i][2], c);
  return out;
}

PixelClass classifyPixel(uint8_t r, uint8_t g, uint8_t b, const ColourClasses& c) {
  const uint8_t px[3] = {r, g, b};
  return classifyPixels(px, 1, c)[0];
}

// ---------------------------------------------------------------- options

void PerceptionOptions::validate() const {
  auto fail = [](const std::string& field, const std::string& why) {
    throw std::invalid_argument(field + ": " + why);
  };
  if (!std::isfinite(colours.target_hue_deg)) fail("colours.target_hue_deg", "must be finite");
  if (!(colours.target_hue_tolerance_deg > 0 && colours.target_hue_tolerance_deg < 180))
    fail("colours.target_hue_tolerance_deg", "must be in (0, 180)");
  if (!(colours.min_saturation > 0 && colours.min_saturation <= 1))
    fail("colours.min_saturation", "must be in (0, 1]");
  if (!(colours.max_table_value_drop >= 0 && colours.max_table_value_drop <= 1))
    fail("colours.max_table_value_drop", "must be in [0, 1]");
  if (!(colours.min_reference_value > 0 && colours.min_reference_value <= 1))
    fail("colours.min_reference_value", "must be in (0, 1]");
  if (min_points_per_quadrant < 1) fail("voxels.min_points_per_quadrant", "must be >= 1");
  if (min_points_per_voxel < 1) fail("voxels.min_points_per_voxel", "must be >= 1");
  if (!(edge_margin_m >= 0) || !std::isfinite(edge_margin_m))
    fail("voxels.edge_margin_m", "must be a finite number >= 0");
  if (!(flying_pixel_max_incidence_deg >= 0 && flying_pixel_max_incidence_deg < 90))
    fail("icp.flying_pixel_max_incidence_deg", "must be in [0, 90) (0: off)");
  if (!(min_point_height_m >= 0) || !std::isfinite(min_point_height_m))
    fail("icp.min_point_height_m", "must be a finite number >= 0 (0: off)");
  if (icp.max_iterations < 1) fail("icp.max_iterations", "must be >= 1");
  if (!(icp.max_correspondence_m > 0) || !std::isfinite(icp.max_correspondence_m))
    fail("icp.max_correspondence_m", "must be a finite number > 0");
  if (!(icp.downsample_leaf_m >= 0) || !std::isfinite(icp.downsample_leaf_m))
    fail("icp.downsample_leaf_m", "must be a finite number >= 0 (0: off)");
  if (icp.model_samples_per_edge < 1) fail("icp.model_samples_per_edge", "must be >= 1");
  if (!(icp.max_correction_m > 0) || !std::isfinite(icp.max_correction_m))
    fail("icp.max_correction_m", "must be > 0");
  if (!(icp.max_correction_deg > 0) || !std::isfinite(icp.max_correction_deg))
    fail("icp.max_correction_deg", "must be > 0");
  if (!(icp.inlier_distance_m > 0) || !std::isfinite(icp.inlier_distance_m))
    fail("icp.inlier_distance_m", "must be > 0");
  if (!(icp.basin_deg >= 0) || !(icp.basin_deg <= 180)) fail("icp.basin_deg", "must be 0 to 180");
  if (!(icp.basin_m >= 0) || !std::isfinite(icp.basin_m))
    fail("icp.basin_m", "must be a finite number >= 0");
  if (!(icp.start_step_deg > 0) || !(icp.start_step_deg <= 90))
    fail("icp.start_step_deg", "must be > 0 and at most 90");

}

// ---------------------------------------------------------------- grid observation

SearchObservation gridObservation(const RgbImageView& image, const Eigen::Isometry3d& camera_pose,
                                  const Intrinsics& K, const SharedOptions& shared,
                                  const PerceptionOptions& options, ObservationKind kind) {
  const GridSpec& grid = shared.grid;
  const GridDecisionRules& rules = shared.grid_rules;
  K.validate();
  grid.validate();
  if (!image.data) throw std::invalid_argument("gridObservation: null image data");
  if (image.width != K.width || image.height != K.height)
    throw std::invalid_argument("gridObservation: image is " + std::to_string(image.width) +
                                " x " + std::to_string(image.height) +
                                " px, the intrinsics say " + std::to_string(K.width) + " x " +
                                std::to_string(K.height));
  if (!camera_pose.matrix().allFinite())
    throw std::invalid_argument("gridObservation: camera pose is not finite");

  SearchObservation obs;
  obs.kind = kind;
  const std::vector<int> cells = visibleCells(grid, camera_pose, K);
  std::vector<int> slot(grid.numCells(), -1);  // cell -> index into `cells`
  for (size_t i = 0; i < cells.size(); ++i) slot[cells[i]] = static_cast<int>(i);
  std::vector<std::array<int, 3>> counts(cells.size(), {0, 0, 0});  // per PixelClass

  const size_t n = static_cast<size_t>(K.width) * K.height;
  const std::vector<PixelClass> cls = classifyPixels(image.data, n, options.colours);
  const Eigen::Matrix3d R = camera_pose.linear();
  const Eigen::Vector3d o = camera_pose.translation();
  int target_pixels = 0;
  for (int v = 0; v < K.height; ++v) {
    for (int u = 0; u < K.width; ++u) {
      // Centre ray of pixel (u, v), table frame; where it meets z = 0.
      const Eigen::Vector3d d = R * Eigen::Vector3d((u + 0.5 - K.cx) / K.fx,
                                                    (v + 0.5 - K.cy) / K.fy, 1.0);
      if (!(d.z() < -1e-12) || !(o.z() > 0)) continue;
      const double t = -o.z() / d.z();
      const double x = o.x() + t * d.x(), y = o.y() + t * d.y();
      const std::optional<Cell2> cell = grid.cellAt(x, y);
      if (!cell) continue;
      const int s = slot[grid.index(*cell)];
      if (s < 0) continue;
      const PixelClass pc = cls[static_cast<size_t>(v) * K.width + u];
      ++counts[s][static_cast<int>(pc)];
      if (pc == PixelClass::kTarget) ++target_pixels;
    }
  }
  if (kind == ObservationKind::kBinary) {
    obs.target_seen = target_pixels >= rules.min_target_pixels;
    return obs;
  }
  for (size_t i = 0; i < cells.size(); ++i) {
    const auto& k = counts[i];
    const int total = k[0] + k[1] + k[2];
    if (total < rules.min_pixels_per_cell) continue;
    const int target = k[static_cast<int>(PixelClass::kTarget)];
    const int other = k[static_cast<int>(PixelClass::kOther)];
    CellValue value = CellValue::kEmpty;
    if (target >= other && target >= rules.min_cell_share * total)
      value = CellValue::kObject;
    else if (other > target && other >= rules.min_cell_share * total)
      value = CellValue::kOtherObject;
    obs.cells.push_back(cells[i]);
    obs.values.push_back(value);
  }
  return obs;
}

// ---------------------------------------------------------------- voxel observation

std::vector<bool> flyingPixels(const CloudView& cloud, const Intrinsics& K,
                               double max_incidence_deg) {
  const size_t n = static_cast<size_t>(K.width) * K.height;
  if (!(max_incidence_deg > 0.0) || cloud.size != n || n == 0 || !cloud.points) return {};
  const double slope = std::tan(std::min(max_incidence_deg, 89.9) * M_PI / 180.0) / K.fx;
  std::vector<bool> out(n, false);
  auto depth = [&](int u, int v) {
    const Eigen::Vector3f& p = cloud.points[static_cast<size_t>(v) * K.width + u];
    return p.allFinite() && p.z() > 0 ? static_cast<double>(p.z())
                                      : std::numeric_limits<double>::quiet_NaN();
  };
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width; ++u) {
      const double z = depth(u, v);
      if (!std::isfinite(z)) continue;
      const double limit = slope * z;  // the steepest depth step of one pixel
      const int nb[4][2] = {{u - 1, v}, {u + 1, v}, {u, v - 1}, {u, v + 1}};
      for (const auto& q : nb) {
        if (q[0] < 0 || q[1] < 0 || q[0] >= K.width || q[1] >= K.height) continue;
        const double zq = depth(q[0], q[1]);
        if (std::isfinite(zq) && z - zq > limit) {  // a nearer neighbour: behind the step
          out[static_cast<size_t>(v) * K.width + u] = true;
          break;
        }
      }
    }
  return out;
}

namespace {

void checkCloud(const CloudView& cloud, const char* who) {
  if (cloud.size > 0 && (!cloud.points || !cloud.rgb))
    throw std::invalid_argument(std::string(who) + ": null points or colours");
}

std::vector<PixelClass> cloudClasses(const CloudView& cloud, const ColourClasses& colours) {
  std::vector<uint8_t> rgb(3 * cloud.size);
  for (size_t i = 0; i < cloud.size; ++i) {
    rgb[3 * i] = static_cast<uint8_t>((cloud.rgb[i] >> 16) & 0xff);
    rgb[3 * i + 1] = static_cast<uint8_t>((cloud.rgb[i] >> 8) & 0xff);
    rgb[3 * i + 2] = static_cast<uint8_t>(cloud.rgb[i] & 0xff);
  }
  return classifyPixels(rgb.data(), cloud.size, colours);
}

struct VoxelStats {
  std::array<std::array<int, 4>, 6> quadrants{};  // [face = 2 axis + high][quadrant]
  int points = 0;
  int target = 0;
};

}  // namespace

PoseObservation voxelObservation(const CloudView& cloud, const Eigen::Isometry3d& camera_pose,
                                 const Intrinsics& K, const SharedOptions& shared,
                                 const PerceptionOptions& options) {
  const GridSpec& grid = shared.grid;
  K.validate();
  grid.validate();
  checkCloud(cloud, "voxelObservation");
  if (!camera_pose.matrix().allFinite())
    throw std::invalid_argument("voxelObservation: camera pose is not finite");
  const std::vector<PixelClass> cls = cloudClasses(cloud, options.colours);
  const Eigen::Vector3d o = camera_pose.translation();
  const double c = grid.cell_size_m;

  // Each point to the face of the voxel it lies on: of the three grid planes nearest to it,
  // the one its ray meets closest to the measured depth (depth noise is along the ray).
  std::unordered_map<int, VoxelStats> stats;
  const bool organised = cloud.size == static_cast<size_t>(K.width) * K.height;
  // Organised clouds: per pixel the voxel (-1: none) and face its point lies on.
  std::vector<int> pixel_voxel(organised ? cloud.size : 0, -1);
  std::vector<int8_t> pixel_face(organised ? cloud.size : 0, -1);
  size_t finite = 0;
  for (size_t i = 0; i < cloud.size; ++i) {
    const Eigen::Vector3f& pf = cloud.points[i];
    if (!pf.allFinite() || !(pf.z() > 0)) continue;
    ++finite;
    const Eigen::Vector3d p = camera_pose * pf.cast<double>();
    // A point more than a cell outside the grid's box lies on no voxel of it (the face found
    // below is within a cell of the point); far ones (a finite 1e30 from a broken driver)
    // would overflow the plane and cell indices.
    if (!(p.x() >= -c && p.y() >= -c && p.z() >= -c && p.x() <= (grid.width + 1) * c &&
          p.y() <= (grid.height + 1) * c && p.z() <= (grid.levels + 1) * c))
      continue;
    const Eigen::Vector3d d = p - o;  // the ray, scaled to reach p at parameter 1
    // Distances along the ray, metres. A point about as near to a second plane is on an edge
    // (within the depth noise either face could have returned it): it is dropped, so that no
    // stray points land on the voxel beyond the edge.
    const double ray_m = d.norm();
    int axis = -1;
    double best = 0, second = std::numeric_limits<double>::infinity(), plane = 0;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(d[k]) < 1e-12) continue;
      const double P = std::round(p[k] / c) * c;
      const double dist = std::abs(P - p[k]) / std::abs(d[k]) * ray_m;
      if (axis < 0 || dist < best) {
        second = axis < 0 ? second : best;
        axis = k;
        best = dist;
        plane = P;
      } else {
        second = std::min(second, dist);
      }
    }
    if (axis < 0 || second < options.edge_margin_m) continue;
    const double t = (plane - o[axis]) / d[axis];
    const Eigen::Vector3d q = o + t * d;
    const long plane_index = std::lround(plane / c);
    Cell3 v;
    int idx[3];
    // The ray enters the voxel beyond the plane: through its low face when it runs towards +k.
    idx[axis] = static_cast<int>(d[axis] > 0 ? plane_index : plane_index - 1);
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    idx[a1] = static_cast<int>(std::floor(q[a1] / c));
    idx[a2] = static_cast<int>(std::floor(q[a2] / c));
    v = Cell3{idx[0], idx[1], idx[2]};
    if (!grid.contains(v)) continue;  // the table (level -1), or off the grid
    const int face = 2 * axis + (d[axis] > 0 ? 0 : 1);
    const int quadrant =
        ((q[a1] / c - idx[a1]) >= 0.5 ? 1 : 0) | ((q[a2] / c - idx[a2]) >= 0.5 ? 2 : 0);
    if (organised) {
      pixel_voxel[i] = grid.index(v);
      pixel_face[i] = static_cast<int8_t>(face);
    }
    VoxelStats& s = stats[grid.index(v)];
    ++s.quadrants[face][quadrant];
    ++s.points;
    if (cls[i] == PixelClass::kTarget) ++s.target;
  }

  if (finite == 0) return PoseObservation{};  // no return at all: nothing seen
  // A quadrant is covered when min_points_per_quadrant points lie in it or (organised
  // clouds) when the pixel that sees the quadrant's centre returned a point on this face: a
  // face seen nearly edge-on is only two or three pixels wide, and its pixel centres may all
  // fall into one half of it although every quadrant centre is in view.
  const Eigen::Isometry3d T_cam_table = camera_pose.inverse();
  auto pixelOf = [&](const Eigen::Vector3d& p_table, size_t* pixel) {
    const Eigen::Vector3d q = T_cam_table * p_table;
    if (!(q.z() > 0)) return false;
    const double u = K.cx + K.fx * q.x() / q.z(), w = K.cy + K.fy * q.y() / q.z();
    if (!(u >= 0 && w >= 0 && u < K.width && w < K.height)) return false;
    *pixel = static_cast<size_t>(std::floor(w)) * K.width + static_cast<size_t>(std::floor(u));
    return true;
  };
  auto quadrantCovered = [&](int voxel, int face, int quadrant, int count) {
    if (count >= options.min_points_per_quadrant) return true;
    if (!organised) return false;
    const Cell3 cv = grid.cell3(voxel);
    const int axis = face / 2, a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    const double lo[3] = {cv.x * c, cv.y * c, cv.z * c};
    Eigen::Vector3d p;
    p[axis] = lo[axis] + ((face & 1) ? c : 0.0);
    p[a1] = lo[a1] + c * ((quadrant & 1) ? 0.75 : 0.25);
    p[a2] = lo[a2] + c * ((quadrant & 2) ? 0.75 : 0.25);
    size_t pixel = 0;
    return pixelOf(p, &pixel) && pixel_voxel[pixel] == voxel && pixel_face[pixel] == face;
  };
  // Voxels with points occlude; a voxel is core when one face has all four quadrants covered.
  std::vector<int> pointed, raw_core;
  for (const auto& kv : stats) {
    if (kv.second.points < options.min_points_per_voxel) continue;
    pointed.push_back(kv.first);
    for (int face = 0; face < 6; ++face) {
      const auto& f = kv.second.quadrants[face];
      if (f[0] + f[1] + f[2] + f[3] == 0) continue;
      bool all = true;
      for (int q = 0; q < 4 && all; ++q) all = quadrantCovered(kv.first, face, q, f[q]);
      if (all) {
        raw_core.push_back(kv.first);
        break;
      }
    }
  }
  std::sort(pointed.begin(), pointed.end());
  std::sort(raw_core.begin(), raw_core.end());



  const std::vector<int> candidates = voxelCandidates(grid, camera_pose, K);
  const std::vector<int> visible =
      visibleVoxels(grid, camera_pose, K, candidates, pointed, shared.visibility);
  // An organised cloud also shows where the camera saw through: a voxel is seen empty only
  // when the ray of the pixel its centre lands in returned a point beyond that centre (no
  // return, or a return in front of it, is no evidence of empty space).
  auto seenThrough = [&](int voxel) {
    if (!organised) return true;
    const Eigen::Vector3d centre = grid.voxelCentre(grid.cell3(voxel));
    size_t pixel = 0;
    if (!pixelOf(centre, &pixel)) return false;
    const Eigen::Vector3f& p = cloud.points[pixel];
    return p.allFinite() && p.z() > (T_cam_table * centre).z();
  };
  PoseObservation obs;
  for (int v : visible) {
    if (std::binary_search(raw_core.begin(), raw_core.end(), v)) {
      const VoxelStats& s = stats.at(v);
      obs.voxels.push_back(v);
      obs.values.push_back(2 * s.target >= s.points ? CellValue::kObject : CellValue::kOtherObject);
    } else if (!std::binary_search(pointed.begin(), pointed.end(), v) && seenThrough(v)) {
      obs.voxels.push_back(v);
      obs.values.push_back(CellValue::kEmpty);
    }  // points but not core: not reported (soft equality)
  }
  return obs;
}

std::vector<Eigen::Vector3d> targetPoints(const CloudView& cloud,
                                          const Eigen::Isometry3d& camera_pose,
                                          const Intrinsics& K, const PerceptionOptions& options) {
  checkCloud(cloud, "targetPoints");
  const std::vector<PixelClass> cls = cloudClasses(cloud, options.colours);
  const std::vector<bool> flying = flyingPixels(cloud, K, options.flying_pixel_max_incidence_deg);
  std::vector<Eigen::Vector3d> out;
  for (size_t i = 0; i < cloud.size; ++i) {
    if (cls[i] != PixelClass::kTarget || !cloud.points[i].allFinite()) continue;
    if (!flying.empty() && flying[i]) continue;
    const Eigen::Vector3d p = camera_pose * cloud.points[i].cast<double>();
    if (p.z() < options.min_point_height_m) continue;  // on the table
    out.push_back(p);
  }
  return out;
}

}  // namespace perception
}  // namespace ape
