// Object frames of discrete poses, model clouds of voxel sets, pose errors, down-sampling.
// Eigen only.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <tuple>

#include "active_pose_estimation/perception/perception.h"

namespace ape {
namespace perception {

Eigen::Isometry3d objectPose(const PlacedObject& pose, const ObjectLibrary& lib,
                             double cell_size_m) {
  return pose.frame(lib, cell_size_m);
}

std::vector<Eigen::Vector3d> modelCloud(const std::vector<Cell3>& voxels, double cell_size_m,
                                        int samples_per_edge) {
  if (samples_per_edge < 1)
    throw std::invalid_argument("modelCloud: samples_per_edge must be >= 1");
  if (!(cell_size_m > 0)) throw std::invalid_argument("modelCloud: cell_size_m must be > 0");
  std::set<std::tuple<int, int, int>> occupied;
  for (const Cell3& v : voxels) occupied.insert({v.x, v.y, v.z});
  std::vector<Eigen::Vector3d> out;
  const int n = samples_per_edge;
  for (const Cell3& v : voxels) {
    const int idx[3] = {v.x, v.y, v.z};
    for (int k = 0; k < 3; ++k) {
      for (int side = 0; side < 2; ++side) {
        if (k == 2 && side == 0 && v.z == 0) continue;  // the bottom, on the table
        int nb[3] = {idx[0], idx[1], idx[2]};
        nb[k] += side ? 1 : -1;
        if (occupied.count({nb[0], nb[1], nb[2]})) continue;  // an inner face
        const int a1 = (k + 1) % 3, a2 = (k + 2) % 3;
        for (int i = 0; i < n; ++i)
          for (int j = 0; j < n; ++j) {
            Eigen::Vector3d p;
            p[k] = idx[k] + side;
            p[a1] = idx[a1] + (i + 0.5) / n;
            p[a2] = idx[a2] + (j + 0.5) / n;
            out.push_back(cell_size_m * p);
          }
      }
    }
  }
  return out;
}

std::vector<Eigen::Vector3d> downsample(const std::vector<Eigen::Vector3d>& points, double leaf_m) {
  std::vector<Eigen::Vector3d> out;
  if (!(leaf_m > 0)) {
    for (const auto& p : points)
      if (p.allFinite()) out.push_back(p);
    return out;
  }
  std::map<std::tuple<long, long, long>, std::pair<Eigen::Vector3d, int>> leaves;
  for (const auto& p : points) {
    if (!p.allFinite()) continue;
    auto& e = leaves[{std::lround(std::floor(p.x() / leaf_m)),
                      std::lround(std::floor(p.y() / leaf_m)),
                      std::lround(std::floor(p.z() / leaf_m))}];
    if (e.second == 0) e.first.setZero();
    e.first += p;
    ++e.second;
  }
  out.reserve(leaves.size());
  for (const auto& kv : leaves) out.push_back(kv.second.first / kv.second.second);
  return out;
}

}  // namespace perception
}  // namespace ape
