#include "active_pose_estimation/perception/nearest_points.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace ape::perception {

namespace {
// A grid of at most this many cells; a sparser set gets coarser cells.
constexpr double kMaxCells = 4.0e6;
}  // namespace

NearestPoints::NearestPoints(const std::vector<Eigen::Vector3f>& points, float max_radius)
    : max_radius_(max_radius) {
  if (!(max_radius > 0.0f) || !std::isfinite(max_radius))
    throw std::invalid_argument("NearestPoints: max_radius must be a finite number > 0");
  std::vector<int> finite;
  finite.reserve(points.size());
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
  Eigen::Vector3f hi = -lo;
  for (size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) continue;
    finite.push_back(static_cast<int>(i));
    lo = lo.cwiseMin(points[i]);
    hi = hi.cwiseMax(points[i]);
  }
  cell_ = max_radius / 4.0f;  // a query within the radius looks at a few shells at most
  if (finite.empty()) {
    origin_.setZero();
    cell_start_.assign(1, 0);
    return;
  }
  const Eigen::Vector3d extent = hi.cast<double>() - lo.cast<double>();  // finite in double
  auto cellsFor = [&](double edge) {
    return ((extent / edge).array().floor() + 1.0).prod();
  };
  while (cellsFor(cell_) > kMaxCells) cell_ *= 2.0f;
  origin_ = lo;
  for (int a = 0; a < 3; ++a) dims_(a) = static_cast<int>(std::floor(extent(a) / cell_)) + 1;

  auto cellOf = [&](const Eigen::Vector3f& p) {
    Eigen::Vector3i c;
    for (int a = 0; a < 3; ++a)
      c(a) = cellIndex(p(a), a);
    return (c.z() * dims_.y() + c.y()) * dims_.x() + c.x();
  };
  const size_t cells = static_cast<size_t>(dims_.prod());
  cell_start_.assign(cells + 1, 0);
  std::vector<int> cell_of(finite.size());
  for (size_t k = 0; k < finite.size(); ++k) {
    cell_of[k] = cellOf(points[finite[k]]);
    ++cell_start_[cell_of[k] + 1];
  }
  for (size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  order_.resize(finite.size());
  sorted_.resize(finite.size());
  std::vector<int> next(cell_start_.begin(), cell_start_.end() - 1);
  for (size_t k = 0; k < finite.size(); ++k) {  // stable: ascending index within a cell
    const int slot = next[cell_of[k]]++;
    order_[slot] = finite[k];
    sorted_[slot] = points[finite[k]];
  }
}

int NearestPoints::cellIndex(float coordinate, int axis) const {
  // In double: across the float range the difference overflows a float. Within the grid's
  // box (plus the radius) the index fits an int.
  const double cell = std::floor((static_cast<double>(coordinate) - origin_(axis)) / cell_);
  return static_cast<int>(std::clamp(cell, 0.0, static_cast<double>(dims_(axis) - 1)));
}

NearestPoints::Match NearestPoints::nearest(const Eigen::Vector3f& query, float radius) const {
  Match best;
  if (order_.empty() || !query.allFinite() || !(radius > 0.0f)) return best;
  const float r2 = radius * radius;  // +infinity for an unbounded search
  // A query farther than the radius from the grid's box has no match (checked in double
  // first: a far query's cell index would not fit an int). Else its cell, clamped onto the
  // grid.
  double outside2 = 0.0;
  for (int a = 0; a < 3; ++a) {
    const double rel = static_cast<double>(query(a)) - origin_(a);
    const double gap = std::max({-rel, rel - static_cast<double>(dims_(a)) * cell_, 0.0});
    outside2 += gap * gap;
  }
  if (outside2 > static_cast<double>(r2)) return best;
  Eigen::Vector3i q;
  for (int a = 0; a < 3; ++a) q(a) = cellIndex(query(a), a);
  float best2 = std::numeric_limits<float>::infinity();
  // The shells that can hold a point within the radius, and no more than the grid has.
  const int reach = std::max({q.x(), q.y(), q.z(), dims_.x() - 1 - q.x(), dims_.y() - 1 - q.y(),
                              dims_.z() - 1 - q.z()});
  const double shells = std::ceil(static_cast<double>(radius) / cell_) + 1.0;
  const int last = shells < reach ? static_cast<int>(shells) : reach;
  for (int s = 0; s <= last; ++s) {
    // Every point in a cell s shells away differs from the query by at least (s - 1) cells
    // along some axis: once the best is nearer than that, no farther shell can beat it.
    const float bound = std::max(0, s - 1) * cell_;
    if (bound * bound > std::min(best2, r2)) break;
    for (int dz = -s; dz <= s; ++dz) {
      const int z = q.z() + dz;
      if (z < 0 || z >= dims_.z()) continue;
      for (int dy = -s; dy <= s; ++dy) {
        const int y = q.y() + dy;
        if (y < 0 || y >= dims_.y()) continue;
        const bool face = std::abs(dz) == s || std::abs(dy) == s;
        for (int dx = -s; dx <= s; dx += (face ? 1 : 2 * std::max(s, 1))) {
          const int x = q.x() + dx;
          if (x < 0 || x >= dims_.x()) continue;
          const int c = (z * dims_.y() + y) * dims_.x() + x;
          for (int k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
            const float d2 = (sorted_[k] - query).squaredNorm();
            if (d2 < best2 || (d2 == best2 && order_[k] < best.index)) {
              best2 = d2;
              best.index = order_[k];
            }
          }
        }
      }
    }
  }
  if (best.index < 0 || best2 > r2) return Match{};
  best.squared_distance = best2;
  return best;
}

}  // namespace ape::perception
