#include "active_pose_estimation/core/camera.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace ape {

Intrinsics Intrinsics::fromFieldOfView(int width, int height, double fov_x_rad) {
  Intrinsics K;
  K.width = width;
  K.height = height;
  K.fx = K.fy = 0.5 * width / std::tan(0.5 * fov_x_rad);
  K.cx = 0.5 * width;
  K.cy = 0.5 * height;
  return K;
}

void Intrinsics::validate() const {
  auto fail = [](const std::string& f, const std::string& why) {
    throw std::invalid_argument("camera." + f + ": " + why);
  };
  if (width < 1) fail("width_px", "must be >= 1");
  if (height < 1) fail("height_px", "must be >= 1");
  if (!(fx > 0 && std::isfinite(fx)) || !(fy > 0 && std::isfinite(fy)))
    fail("fx/fy", "must be finite numbers > 0");
  if (!std::isfinite(cx) || !std::isfinite(cy)) fail("cx/cy", "must be finite");
}

void VisibilityOptions::validate() const {
  auto check = [](const char* field, double v) {
    if (!(v >= 0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("voxels.") + field + ": must be >= 0");
  };
  check("min_face_area_px", min_face_area_px);
  check("min_face_width_px", min_face_width_px);
  check("min_border_px", min_border_px);
  check("min_depth_m", min_depth_m);
  check("max_depth_m", max_depth_m);
  check("stereo_baseline_m", stereo_baseline_m);
  if (max_depth_m > 0.0 && !(max_depth_m > min_depth_m))
    throw std::invalid_argument("voxels.max_depth_m: must be 0 (no limit) or > min_depth_m");
}

Eigen::Matrix3d CameraSpec::orientation() const {
  Eigen::Matrix3d down;
  down << 1, 0, 0,  //
      0, -1, 0,     //
      0, 0, -1;
  if (tilt_deg == 0.0 && yaw_deg == 0.0) return down;  // exactly, as the reference study had it
  const double d = M_PI / 180.0;
  return Eigen::AngleAxisd(yaw_deg * d, Eigen::Vector3d::UnitZ()).toRotationMatrix() * down *
         Eigen::AngleAxisd(tilt_deg * d, Eigen::Vector3d::UnitX()).toRotationMatrix();
}

void CameraSpec::validate() const {
  intrinsics.validate();
  if (!(height_m > 0) || !std::isfinite(height_m))
    throw std::invalid_argument("camera.height_m: must be > 0");
  if (!(tilt_deg >= 0.0 && tilt_deg <= kMaxTiltDeg))
    throw std::invalid_argument("camera.tilt_deg: must be in [0, " +
                                std::to_string(static_cast<int>(kMaxTiltDeg)) + "]");
  if (!(std::abs(yaw_deg) < 360.0))
    throw std::invalid_argument("camera.yaw_deg: must be in (-360, 360)");
}

CameraAngles cameraAngles(const Eigen::Matrix3d& R) {
  CameraAngles a;
  const Eigen::Vector3d z = R.col(2);
  a.tilt_deg = std::acos(std::clamp(-z.z(), -1.0, 1.0)) * 180.0 / M_PI;
  // Tilted, the optical axis leans towards Rz(yaw) (0, 1, 0); straight down (or nearly: the
  // axis's lean is then noise), the optical x axis is Rz(yaw) (1, 0, 0).
  const double lean = std::hypot(z.x(), z.y());
  a.yaw_deg = (lean > 1e-3 ? std::atan2(-z.x(), z.y()) : std::atan2(R(1, 0), R(0, 0))) * 180.0 /
              M_PI;
  CameraSpec spec;
  spec.tilt_deg = std::min(a.tilt_deg, CameraSpec::kMaxTiltDeg);
  spec.yaw_deg = a.yaw_deg;
  const Eigen::AngleAxisd rest(spec.orientation().transpose() * R);
  a.residual_deg = std::abs(rest.angle()) * 180.0 / M_PI;
  return a;
}

CameraSpec referenceCamera(const GridSpec& grid) {
  CameraSpec c;
  c.height_m = 0.20;
  // A 5-cell wide footprint at the table: 2 atan(2.5 c / h).
  c.intrinsics = Intrinsics::fromFieldOfView(64, 64, 2.0 * std::atan(2.5 * grid.cell_size_m / c.height_m));
  return c;
}

Eigen::Isometry3d cameraPoseAt(double x_m, double y_m, const CameraSpec& camera) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = camera.orientation();
  T.translation() = Eigen::Vector3d(x_m, y_m, camera.height_m);
  return T;
}

Eigen::Isometry3d cameraPoseOverCell(const GridSpec& grid, Cell2 cell, const CameraSpec& camera) {
  const Eigen::Vector3d c = grid.cellCentre(cell);
  return cameraPoseAt(c.x(), c.y(), camera);
}

bool projectToImage(const Eigen::Isometry3d& camera_pose, const Intrinsics& K,
                    const Eigen::Vector3d& p_table, Eigen::Vector2d* uv) {
  const Eigen::Vector3d p = camera_pose.inverse() * p_table;
  if (!(p.z() > 1e-9)) return false;
  const double u = K.cx + K.fx * p.x() / p.z();
  const double v = K.cy + K.fy * p.y() / p.z();
  if (uv) *uv = Eigen::Vector2d(u, v);
  return u >= 0.0 && v >= 0.0 && u < K.width && v < K.height;
}

std::vector<Cell2> viewOffsets(const CameraSpec& camera, double cell_size_m) {
  const Intrinsics& K = camera.intrinsics;
  const double H = camera.height_m, c = cell_size_m;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = camera.orientation();
  pose.translation() = Eigen::Vector3d(0.0, 0.0, H);
  // How far the view reaches: where the image's corner rays meet the table.
  double reach_m = 0.0;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d d =
        pose.linear() * Eigen::Vector3d((((k & 1) ? K.width : 0) - K.cx) / K.fx,
                                        (((k & 2) ? K.height : 0) - K.cy) / K.fy, 1.0);
    const double t = d.z() < -1e-9 ? H / -d.z() : std::numeric_limits<double>::infinity();
    const double x = t * d.x(), y = t * d.y();
    if (!(std::hypot(x, y) <= 64.0 * c))
      throw std::invalid_argument(
          "camera: a corner of its image looks " +
          std::string(std::isfinite(t) ? "more than 64 cells away" : "above the horizon") +
          " (tilt plus the half field of view too large): no bounded view of the table");
    reach_m = std::max({reach_m, std::abs(x), std::abs(y)});
  }
  const int span = static_cast<int>(std::ceil(reach_m / c)) + 2;
  std::vector<Cell2> out;
  for (int dy = -span; dy <= span; ++dy)
    for (int dx = -span; dx <= span; ++dx)
      if (projectToImage(pose, K, Eigen::Vector3d(dx * c, dy * c, 0.0)))
        out.push_back(Cell2{dx, dy});
  return out;
}

CameraCells cameraCells(const GridSpec& grid, const CameraSpec& camera) {
  const std::vector<Cell2> view = viewOffsets(camera, grid.cell_size_m);
  if (view.empty())
    throw std::invalid_argument("camera: no table cell's centre is in the image");
  // Margins west, east, south, north; grown one cell at a time on the side that brings the
  // most uncovered table cells into some view, until none is left.
  int m[4] = {0, 0, 0, 0};
  auto uncovered = [&](const int* mm) {
    int n = 0;
    for (int y = 0; y < grid.height; ++y)
      for (int x = 0; x < grid.width; ++x) {
        bool seen = false;
        for (const Cell2& r : view) {
          const int ax = x - r.x, ay = y - r.y;  // the camera cell that sees (x, y) this way
          if (ax >= -mm[0] && ax < grid.width + mm[1] && ay >= -mm[2] && ay < grid.height + mm[3]) {
            seen = true;
            break;
          }
        }
        n += !seen;
      }
    return n;
  };
  for (int left = uncovered(m); left > 0;) {
    int best = -1, best_left = left;
    for (int side = 0; side < 4; ++side) {
      int trial[4] = {m[0], m[1], m[2], m[3]};
      ++trial[side];
      const int n = uncovered(trial);
      if (n < best_left) best = side, best_left = n;
    }
    if (best < 0) {  // no single side helps (the corners need two): widen every side
      for (int side = 0; side < 4; ++side) ++m[side];
    } else {
      ++m[best];
    }
    left = uncovered(m);
    if (*std::max_element(m, m + 4) > CameraCells::kMaxMargin)
      throw std::invalid_argument(
          "camera: some table cells come into no view from up to " +
          std::to_string(CameraCells::kMaxMargin) + " cells beyond the table's edges");
  }
  double sx = 0.0, sy = 0.0;
  for (const Cell2& r : view) sx += r.x, sy += r.y;
  const Cell2 centre{static_cast<int>(std::lround(sx / view.size())),
                     static_cast<int>(std::lround(sy / view.size()))};
  return CameraCells(grid, m[0], m[1], m[2], m[3], centre);
}

std::vector<int> visibleCells(const GridSpec& grid, const Eigen::Isometry3d& camera_pose,
                              const Intrinsics& K) {
  std::vector<int> out;
  for (int y = 0; y < grid.height; ++y)
    for (int x = 0; x < grid.width; ++x)
      if (projectToImage(camera_pose, K, grid.cellCentre(Cell2{x, y})))
        out.push_back(grid.index(Cell2{x, y}));
  return out;
}

namespace {
Eigen::Vector3d topCentre(const GridSpec& grid, Cell3 c) {
  Eigen::Vector3d p = grid.voxelCentre(c);
  p.z() += 0.5 * grid.cell_size_m;
  return p;
}
}  // namespace

std::vector<int> voxelsInView(const GridSpec& grid, const Eigen::Isometry3d& camera_pose,
                              const Intrinsics& K) {
  std::vector<int> out;
  for (int z = 0; z < grid.levels; ++z)
    for (int y = 0; y < grid.height; ++y)
      for (int x = 0; x < grid.width; ++x) {
        const Cell3 c{x, y, z};
        if (projectToImage(camera_pose, K, topCentre(grid, c))) out.push_back(grid.index(c));
      }
  return out;
}

std::vector<int> voxelCandidates(const GridSpec& grid, const Eigen::Isometry3d& camera_pose,
                                 const Intrinsics& K) {
  // A column is a candidate when the image rectangle meets the projection of one of its
  // voxels: the bounding box of its corners' images where all of them are in front of the
  // camera, else (a box the image plane cuts) the column counts when a corner is in front.
  const Eigen::Isometry3d T = camera_pose.inverse();
  const double c = grid.cell_size_m;
  // Only columns that meet the view's frustum between the table and the top level can: the
  // bounding box of where the image's corner rays cross those two planes (all of the table
  // when a corner ray does not come down through both).
  const double top = grid.levels * c;
  const Eigen::Vector3d o = camera_pose.translation();
  int x0 = 0, x1 = grid.width - 1, y0 = 0, y1 = grid.height - 1;
  {
    double lo_x = 1e300, hi_x = -1e300, lo_y = 1e300, hi_y = -1e300;
    bool bounded = o.z() > top;
    for (int k = 0; k < 4 && bounded; ++k) {
      const Eigen::Vector3d d =
          camera_pose.linear() *
          Eigen::Vector3d((((k & 1) ? K.width : 0) - K.cx) / K.fx,
                          (((k & 2) ? K.height : 0) - K.cy) / K.fy, 1.0);
      if (!(d.z() < -1e-9)) {
        bounded = false;
        break;
      }
      for (double z : {0.0, top}) {
        const double t = (z - o.z()) / d.z();
        lo_x = std::min(lo_x, o.x() + t * d.x());
        hi_x = std::max(hi_x, o.x() + t * d.x());
        lo_y = std::min(lo_y, o.y() + t * d.y());
        hi_y = std::max(hi_y, o.y() + t * d.y());
      }
    }
    if (bounded) {
      x0 = std::max(x0, static_cast<int>(std::floor(lo_x / c)) - 1);
      x1 = std::min(x1, static_cast<int>(std::floor(hi_x / c)) + 1);
      y0 = std::max(y0, static_cast<int>(std::floor(lo_y / c)) - 1);
      y1 = std::min(y1, static_cast<int>(std::floor(hi_y / c)) + 1);
    }
  }
  std::vector<bool> column(grid.numCells(), false);
  for (int cell = 0; cell < grid.numCells(); ++cell) {
    const Cell2 cc = grid.cell2(cell);
    if (cc.x < x0 || cc.x > x1 || cc.y < y0 || cc.y > y1) continue;
    for (int z = 0; z < grid.levels && !column[cell]; ++z) {
      double u0 = 1e300, u1 = -1e300, v0 = 1e300, v1 = -1e300;
      int in_front = 0;
      for (int k = 0; k < 8; ++k) {
        const Eigen::Vector3d p = T * Eigen::Vector3d((cc.x + (k & 1)) * c,
                                                      (cc.y + ((k >> 1) & 1)) * c,
                                                      (z + ((k >> 2) & 1)) * c);
        if (!(p.z() > 1e-9)) continue;
        ++in_front;
        const double u = K.cx + K.fx * p.x() / p.z(), v = K.cy + K.fy * p.y() / p.z();
        u0 = std::min(u0, u);
        u1 = std::max(u1, u);
        v0 = std::min(v0, v);
        v1 = std::max(v1, v);
      }
      if (in_front == 0) continue;
      if (in_front < 8 || (u1 >= 0.0 && u0 < K.width && v1 >= 0.0 && v0 < K.height))
        column[cell] = true;
    }
  }
  std::vector<int> out;
  for (int z = 0; z < grid.levels; ++z)
    for (int cell = 0; cell < grid.numCells(); ++cell)
      if (column[cell]) {
        const Cell2 cc = grid.cell2(cell);
        out.push_back(grid.index(Cell3{cc.x, cc.y, z}));
      }
  return out;  // ascending: level-major, then cell index
}

namespace {

// True when the segment from o to p (excluding its last 1e-9) crosses the box [lo, hi].
bool segmentHitsBox(const Eigen::Vector3d& o, const Eigen::Vector3d& p, const Eigen::Vector3d& lo,
                    const Eigen::Vector3d& hi) {
  double t0 = 0.0, t1 = 1.0 - 1e-9;
  const Eigen::Vector3d d = p - o;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-15) {
      if (o[k] <= lo[k] || o[k] >= hi[k]) return false;
      continue;
    }
    double a = (lo[k] - o[k]) / d[k], b = (hi[k] - o[k]) / d[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 >= t1) return false;
  }
  return true;
}

}  // namespace

std::vector<int> visibleVoxels(const GridSpec& grid, const Eigen::Isometry3d& camera_pose,
                               const Intrinsics& K, const std::vector<int>& candidates,
                               const std::vector<int>& occluders,
                               const VisibilityOptions& options) {
  const Eigen::Isometry3d T_cam_table = camera_pose.inverse();
  const Eigen::Vector3d o = camera_pose.translation();
  const double c = grid.cell_size_m;
  const bool stereo = options.stereo_baseline_m > 0.0;
  const Eigen::Vector3d o2 = camera_pose * Eigen::Vector3d(options.stereo_baseline_m, 0.0, 0.0);
  const double max_depth =
      options.max_depth_m > 0.0 ? options.max_depth_m : std::numeric_limits<double>::infinity();
  struct Box {
    int index;
    Eigen::Vector3d lo, hi;
  };
  std::vector<Box> boxes;
  boxes.reserve(occluders.size());
  for (int i : occluders) {
    const Cell3 v = grid.cell3(i);
    const Eigen::Vector3d lo(v.x * c, v.y * c, v.z * c);
    boxes.push_back({i, lo, lo + Eigen::Vector3d::Constant(c)});
  }
  // The image point of p, and (when asked) its depth along the optical axis.
  auto project = [&](const Eigen::Vector3d& p, Eigen::Vector2d* uv, double* depth = nullptr) {
    const Eigen::Vector3d q = T_cam_table * p;
    if (!(q.z() > 1e-9)) return false;
    *uv = Eigen::Vector2d(K.cx + K.fx * q.x() / q.z(), K.cy + K.fy * q.y() / q.z());
    if (depth) *depth = q.z();
    return true;
  };
  std::vector<int> out;
  for (int idx : candidates) {
    const Cell3 v = grid.cell3(idx);
    const Eigen::Vector3d lo(v.x * c, v.y * c, v.z * c);
    const Eigen::Vector3d hi = lo + Eigen::Vector3d::Constant(c);
    bool seen = false;
    // Faces: axis k, side s (0: the low face, 1: the high face); never the bottom.
    for (int k = 0; k < 3 && !seen; ++k) {
      for (int side = 0; side < 2 && !seen; ++side) {
        if (k == 2 && side == 0) continue;
        const double plane = side ? hi[k] : lo[k];
        if (side ? o[k] <= plane : o[k] >= plane) continue;  // turned away from the camera
        if (stereo && (side ? o2[k] <= plane : o2[k] >= plane)) continue;  // from the second
        const int a1 = (k + 1) % 3, a2 = (k + 2) % 3;
        Eigen::Vector3d corner[4];
        for (int q = 0; q < 4; ++q) {
          corner[q][k] = plane;
          corner[q][a1] = (q == 1 || q == 2) ? hi[a1] : lo[a1];
          corner[q][a2] = (q >= 2) ? hi[a2] : lo[a2];
        }
        Eigen::Vector2d uv[4];
        bool ok = true;
        for (int q = 0; q < 4 && ok; ++q) ok = project(corner[q], &uv[q]);
        if (!ok) continue;
        double area = 0.0;
        for (int q = 0; q < 4; ++q) {
          const auto& p0 = uv[q];
          const auto& p1 = uv[(q + 1) % 4];
          area += p0.x() * p1.y() - p1.x() * p0.y();
        }
        area = std::abs(0.5 * area);
        if (area < options.min_face_area_px) continue;
        // Its width across each pair of sides: a sliver seen at a grazing angle has too few
        // pixel columns for points in both of its halves.
        const double len_a1 = 0.5 * ((uv[1] - uv[0]).norm() + (uv[2] - uv[3]).norm());
        const double len_a2 = 0.5 * ((uv[3] - uv[0]).norm() + (uv[2] - uv[1]).norm());
        if (std::min(area / std::max(len_a1, 1e-9), area / std::max(len_a2, 1e-9)) <
            options.min_face_width_px)
          continue;
        bool all = true;
        for (int q = 0; q < 4 && all; ++q) {
          Eigen::Vector3d p;
          p[k] = plane;
          p[a1] = lo[a1] + c * ((q & 1) ? 0.75 : 0.25);
          p[a2] = lo[a2] + c * ((q & 2) ? 0.75 : 0.25);
          Eigen::Vector2d px;
          double depth = 0.0;
          const double m = options.min_border_px;
          if (!project(p, &px, &depth) || px.x() < m || px.y() < m || px.x() >= K.width - m ||
              px.y() >= K.height - m || !(depth >= options.min_depth_m && depth <= max_depth)) {
            all = false;
            break;
          }
          for (const Box& b : boxes) {
            if (b.index == idx) continue;
            if (segmentHitsBox(o, p, b.lo, b.hi) || (stereo && segmentHitsBox(o2, p, b.lo, b.hi))) {
              all = false;
              break;
            }
          }
        }
        seen = all;
      }
    }
    if (seen) out.push_back(idx);
  }
  return out;
}

}  // namespace ape
