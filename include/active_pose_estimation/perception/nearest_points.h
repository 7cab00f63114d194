// Exact nearest-neighbour queries within a bounded radius over a fixed set of 3D points: the
// correspondence search of the ICP refinement (icp.cpp) and of its fit quality.
//
// The points are binned into a uniform grid of cubic cells; a query searches shells of cells
// around its own, nearest first, and stops as soon as no point in a farther shell can be
// nearer than the best one found, or the shells lie beyond the radius. No per-query
// allocation: the ICP's hundred thousand queries per episode cost about what their distance
// computations cost.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace ape::perception {

class NearestPoints {
 public:
  /// `points`: the set (non-finite points are left out); `max_radius`: no query looks
  /// farther (> 0, finite). Throws std::invalid_argument for a bad radius.
  NearestPoints(const std::vector<Eigen::Vector3f>& points, float max_radius);

  struct Match {
    int index = -1;          ///< into the constructor's `points`; -1: none within the radius
    float squared_distance = 0.0f;
  };
  /// The nearest point to `query` no farther than the radius (of equally near ones, the
  /// lowest index). A non-finite query has no match.
  Match nearest(const Eigen::Vector3f& query) const { return nearest(query, max_radius_); }
  /// The same within `radius` instead (> 0; +infinity: the nearest point of all). The grid's
  /// cells are sized for the constructor's radius: a much larger one searches more of them.
  Match nearest(const Eigen::Vector3f& query, float radius) const;

  size_t size() const { return order_.size(); }

 private:
  /// The cell along `axis` of `coordinate`, clamped onto the grid.
  int cellIndex(float coordinate, int axis) const;

  float max_radius_;
  float cell_;                   ///< edge of a grid cell
  Eigen::Vector3f origin_;       ///< corner of cell (0, 0, 0)
  Eigen::Vector3i dims_ = Eigen::Vector3i::Zero();
  std::vector<int> cell_start_;  ///< per cell (x fastest), its first entry in order_; + end
  std::vector<int> order_;       ///< point indices sorted by cell
  std::vector<Eigen::Vector3f> sorted_;  ///< the points in order_'s order
};

}  // namespace ape::perception
