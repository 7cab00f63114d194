#include "active_pose_estimation/core/camera.h"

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
  if (!(fx > 0) || !(fy > 0)) fail("fx/fy", "must be > 0");
  if (!std::isfinite(cx) || !std::isfinite(cy)) fail("cx/cy", "must be finite");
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

std::vector<int> unoccludedVoxels(const GridSpec& grid, const Eigen::Isometry3d& camera_pose,
                                  const std::vector<int>& in_view,
                                  const std::vector<bool>& occupied) {
  std::vector<int> out;
  const Eigen::Vector3d o = camera_pose.translation();
  const double c = grid.cell_size_m;
  for (int idx : in_view) {
    const Cell3 target = grid.cell3(idx);
    // Aim just inside the top face so the ray ends in the target voxel.
    Eigen::Vector3d end = topCentre(grid, target);
    end.z() -= 1e-6 * c;
    const Eigen::Vector3d d = end - o;
    // Amanatides-Woo traversal from the camera to the target voxel.
    Eigen::Vector3d pos = o / c;
    Cell3 cur{static_cast<int>(std::floor(pos.x())), static_cast<int>(std::floor(pos.y())),
              static_cast<int>(std::floor(pos.z()))};
    int step[3];
    double t_max[3], t_delta[3];
    for (int k = 0; k < 3; ++k) {
      const double dk = d[k] / c;
      const int ck = k == 0 ? cur.x : (k == 1 ? cur.y : cur.z);
      if (dk > 0) {
        step[k] = 1;
        t_max[k] = (ck + 1 - pos[k]) / dk;
        t_delta[k] = 1.0 / dk;
      } else if (dk < 0) {
        step[k] = -1;
        t_max[k] = (ck - pos[k]) / dk;
        t_delta[k] = -1.0 / dk;
      } else {
        step[k] = 0;
        t_max[k] = t_delta[k] = std::numeric_limits<double>::infinity();
      }
    }
    bool blocked = false;
    for (int guard = 0; guard < 4 * (grid.width + grid.height + grid.levels) + 64; ++guard) {
      if (cur == target) break;
      if (grid.contains(cur) && occupied[grid.index(cur)]) {
        blocked = true;
        break;
      }
      const int k = (t_max[0] < t_max[1]) ? (t_max[0] < t_max[2] ? 0 : 2)
                                          : (t_max[1] < t_max[2] ? 1 : 2);
      if (t_max[k] > 1.0) break;  // reached the end point
      if (k == 0) cur.x += step[0];
      else if (k == 1) cur.y += step[1];
      else cur.z += step[2];
      t_max[k] += t_delta[k];
    }
    if (!blocked) out.push_back(idx);
  }
  return out;
}

}  // namespace ape
