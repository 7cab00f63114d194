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
  const Shape& shape = lib.get(pose.object);
  if (pose.orientation < 0 || pose.orientation >= Shape::kNumOrientations)
    throw std::invalid_argument("objectPose: orientation " + std::to_string(pose.orientation) +
                                " (0..7)");
  if (!(cell_size_m > 0)) throw std::invalid_argument("objectPose: cell_size_m must be > 0");
  const Orientation& ori = shape.orientation(pose.orientation);
  // Object frame: glyph column u along x, row from the bottom v along y (flat) or z (upright);
  // the object's cubes are [u, u+1] x [v, v+1] (x [0, 1]) in cell units.
  Eigen::Matrix3d R = Eigen::AngleAxisd(ori.yaw_quarter_turns * M_PI / 2, Eigen::Vector3d::UnitZ())
                          .toRotationMatrix();
  // Exact quarter turns: no rounding noise in the poses of the discrete hypotheses.
  R = R.array().round().matrix();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  for (const Cell2& g : shape.glyphCells()) {
    for (int k = 0; k < 8; ++k) {
      const double a = g.x + (k & 1), b = g.y + ((k >> 1) & 1), w = (k >> 2) & 1;
      const Eigen::Vector3d corner = ori.placement == Placement::kFlat ? Eigen::Vector3d(a, b, w)
                                                                       : Eigen::Vector3d(a, w, b);
      lo = lo.cwiseMin(R * corner);
    }
  }
  // The rotated cubes normalised to a zero minimum are the orientation's cells; the anchor
  // moves them to the pose.
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = cell_size_m * (Eigen::Vector3d(pose.anchor.x, pose.anchor.y, 0.0) - lo);
  return T;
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

PoseError poseError(const Eigen::Isometry3d& estimate, const PlacedObject& truth,
                    const ObjectLibrary& lib, double cell_size_m) {
  std::vector<Cell3> want = truth.voxels(lib);
  std::sort(want.begin(), want.end());
  PoseError best;
  bool found = false;
  for (int o = 0; o < Shape::kNumOrientations; ++o) {
    // Poses with the same voxels share the anchor (the minimum corner of the voxels).
    PlacedObject alt = truth;
    alt.orientation = o;
    std::vector<Cell3> got = alt.voxels(lib);
    std::sort(got.begin(), got.end());
    if (got != want) continue;
    const Eigen::Isometry3d T = objectPose(alt, lib, cell_size_m);
    PoseError e;
    e.translation_m = (estimate.translation() - T.translation()).norm();
    e.rotation_rad = Eigen::AngleAxisd(estimate.linear().transpose() * T.linear()).angle();
    // Symmetric alternatives differ by at least a quarter turn: the nearest rotation first.
    if (!found || e.rotation_rad < best.rotation_rad - 1e-9 ||
        (std::abs(e.rotation_rad - best.rotation_rad) <= 1e-9 &&
         e.translation_m < best.translation_m)) {
      best = e;
      found = true;
    }
  }
  return best;
}

}  // namespace perception
}  // namespace ape
