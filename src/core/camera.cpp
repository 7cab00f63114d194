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
}

CameraSpec referenceCamera(const GridSpec& grid) {
  CameraSpec c;
  c.height_m = 0.20;
  // A 5-cell wide footprint at the table: 2 atan(2.5 c / h).
  c.intrinsics = Intrinsics::fromFieldOfView(64, 64, 2.0 * std::atan(2.5 * grid.cell_size_m / c.height_m));
  return c;
}

Eigen::Isometry3d cameraPoseOverCell(const GridSpec& grid, Cell2 cell, double height_m) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d R;
  R << 1, 0, 0,  //
      0, -1, 0,  //
      0, 0, -1;
  T.linear() = R;
  T.translation() = grid.cellCentre(cell) + Eigen::Vector3d(0, 0, height_m);
  return T;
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
  std::vector<bool> column(grid.numCells(), false);
  for (int cell : visibleCells(grid, camera_pose, K)) {
    const Cell2 cc = grid.cell2(cell);
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const Cell2 n{cc.x + dx, cc.y + dy};
        if (grid.contains(n)) column[grid.index(n)] = true;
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
  auto project = [&](const Eigen::Vector3d& p, Eigen::Vector2d* uv) {
    const Eigen::Vector3d q = T_cam_table * p;
    if (!(q.z() > 1e-9)) return false;
    *uv = Eigen::Vector2d(K.cx + K.fx * q.x() / q.z(), K.cy + K.fy * q.y() / q.z());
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
          const double m = options.min_border_px;
          if (!project(p, &px) || px.x() < m || px.y() < m || px.x() >= K.width - m ||
              px.y() >= K.height - m) {
            all = false;
            break;
          }
          for (const Box& b : boxes) {
            if (b.index == idx) continue;
            if (segmentHitsBox(o, p, b.lo, b.hi)) {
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
