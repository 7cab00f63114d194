#include "active_pose_estimation/core/view_raster.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>

namespace ape {

void GridDecisionRules::validate() const {
  if (!(min_cell_share > 0 && min_cell_share <= 1))
    throw std::invalid_argument("grid.min_cell_share: must be in (0, 1]");
  if (min_pixels_per_cell < 1)
    throw std::invalid_argument("grid.min_pixels_per_cell: must be >= 1");
  if (min_target_pixels < 1) throw std::invalid_argument("binary.min_target_pixels: must be >= 1");
}

namespace {

// True when the segment o -> q meets the box [lo, hi] (slab method, closed).
bool segmentMeetsBox(const Eigen::Vector3d& o, const Eigen::Vector3d& q, const Eigen::Vector3d& lo,
                     const Eigen::Vector3d& hi) {
  double t0 = 0.0, t1 = 1.0;
  const Eigen::Vector3d d = q - o;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-15) {
      if (o[k] < lo[k] || o[k] > hi[k]) return false;
      continue;
    }
    double a = (lo[k] - o[k]) / d[k], b = (hi[k] - o[k]) / d[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return false;
  }
  return true;
}

int popcount(const ViewRaster::CellBits& b) {
  int n = 0;
  for (uint64_t w : b) n += __builtin_popcountll(w);
  return n;
}

}  // namespace

ViewRaster::ViewRaster(const CameraSpec& camera, double cell_size_m, int levels,
                       const GridDecisionRules& rules)
    : rules_(rules), levels_(levels) {
  const Intrinsics& K = camera.intrinsics;
  camera.validate();
  rules_.validate();
  const double H = camera.height_m, c = cell_size_m;
  if (!(c > 0) || !std::isfinite(c)) throw std::invalid_argument("grid.cell_size_m: must be > 0");
  if (levels < 1) throw std::invalid_argument("grid.levels: must be >= 1");
  if (!(H > levels * c) || !std::isfinite(H))
    throw std::invalid_argument("camera.height_m: " + std::to_string(H) +
                                " m is not above the top voxel level (" +
                                std::to_string(levels * c) + " m)");
  // The camera is at (0, 0, H) relative to its cell's centre, in its orientation R. The table
  // point of a ray through image point (u, v), relative to the centre of the camera's cell, or
  // nothing when the ray does not come down to the table.
  const Eigen::Matrix3d R = camera.orientation();
  auto tablePointAt = [&](double u, double v) -> std::optional<Eigen::Vector2d> {
    const Eigen::Vector3d d = R * Eigen::Vector3d((u - K.cx) / K.fx, (v - K.cy) / K.fy, 1.0);
    if (!(d.z() < -1e-9)) return std::nullopt;
    const double t = H / -d.z();
    return Eigen::Vector2d(t * d.x(), t * d.y());
  };
  // The cells in view: their centre lands in the image (viewOffsets(), as perception's
  // visibleCells()); it refuses a view that reaches the horizon. Every pixel whose point lies
  // in one counts.
  const std::vector<Cell2> visible = viewOffsets(camera, c);
  // Its extent across the image's middle, either way: less than a cell makes no observation.
  const double mu = 0.5 * K.width, mv = 0.5 * K.height;
  const double view_x_m = (*tablePointAt(K.width, mv) - *tablePointAt(0.0, mv)).norm();
  const double view_y_m = (*tablePointAt(mu, K.height) - *tablePointAt(mu, 0.0)).norm();
  if (!(view_x_m >= c && view_y_m >= c))
    throw std::invalid_argument("camera: its view of the table is " + std::to_string(view_x_m) +
                                " m x " + std::to_string(view_y_m) +
                                " m, less than one cell: no grid observation can be made");
  // The table point of each pixel's centre ray (all come down: the image is convex).
  auto tablePoint = [&](int u, int v) { return *tablePointAt(u + 0.5, v + 0.5); };
  auto cellOf = [&](const Eigen::Vector2d& q) {
    return Cell2{static_cast<int>(std::floor(q.x() / c + 0.5)),
                 static_cast<int>(std::floor(q.y() / c + 0.5))};
  };
  if (visible.empty())
    throw std::invalid_argument(
        "camera: no table cell's centre is in the image (field of view below one cell at the "
        "camera height)");
  auto visibleIndex = [&](Cell2 cell) {
    const auto it = std::lower_bound(visible.begin(), visible.end(), cell, [](Cell2 a, Cell2 b) {
      return a.y != b.y ? a.y < b.y : a.x < b.x;
    });
    return it != visible.end() && *it == cell ? static_cast<int>(it - visible.begin()) : -1;
  };
  std::vector<int> pixels(visible.size(), 0);
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width; ++u) {
      const int i = visibleIndex(cellOf(tablePoint(u, v)));
      if (i >= 0) ++pixels[i];
    }
  // A regular sample of the pixels with at most kMaxSamplesPerCell in any cell.
  const int most = *std::max_element(pixels.begin(), pixels.end());
  stride_ = std::max(1, static_cast<int>(std::ceil(std::sqrt(most / double(kMaxSamplesPerCell)))));
  std::vector<std::vector<Eigen::Vector2d>> samples(visible.size());
  for (;; ++stride_) {
    for (auto& s : samples) s.clear();
    const int off = stride_ / 2;
    bool fits = true;
    for (int v = off; v < K.height && fits; v += stride_)
      for (int u = off; u < K.width; u += stride_) {
        const Eigen::Vector2d q = tablePoint(u, v);
        const int i = visibleIndex(cellOf(q));
        if (i < 0) continue;
        samples[i].push_back(q);
        if (static_cast<int>(samples[i].size()) > kMaxSamplesPerCell) {
          fits = false;
          break;
        }
      }
    if (fits) break;
  }
  // Reported cells: enough pixels (and at least one sample).
  std::vector<std::vector<Eigen::Vector2d>> kept;
  for (size_t i = 0; i < visible.size(); ++i) {
    if (pixels[i] < rules_.min_pixels_per_cell || samples[i].empty()) continue;
    cells_.push_back(visible[i]);
    cell_pixels_.push_back(pixels[i]);
    cell_samples_.push_back(static_cast<int>(samples[i].size()));
    kept.push_back(std::move(samples[i]));
  }
  if (cells_.empty())
    throw std::invalid_argument("camera: no table cell gets " +
                                std::to_string(rules_.min_pixels_per_cell) +
                                " pixels (perception.grid.min_pixels_per_cell)");
  min_x_ = min_y_ = 1 << 30;
  int max_x = -(1 << 30), max_y = -(1 << 30);
  for (const Cell2& cl : cells_) {
    min_x_ = std::min(min_x_, cl.x);
    min_y_ = std::min(min_y_, cl.y);
    max_x = std::max(max_x, cl.x);
    max_y = std::max(max_y, cl.y);
    radius_ = std::max({radius_, std::abs(cl.x), std::abs(cl.y)});
  }
  span_x_ = max_x - min_x_ + 1;
  span_y_ = max_y - min_y_ + 1;
  cell_lookup_.assign(static_cast<size_t>(span_x_) * span_y_, -1);
  for (size_t i = 0; i < cells_.size(); ++i)
    cell_lookup_[(cells_[i].x - min_x_) + span_x_ * (cells_[i].y - min_y_)] = static_cast<int>(i);

  // Per cube near the camera, the sampled rays of each cell that meet it.
  const int side = 2 * radius_ + 1;
  cubes_.resize(static_cast<size_t>(side) * side * levels_);
  const Eigen::Vector3d o(0.0, 0.0, H);
  for (int z = 0; z < levels_; ++z)
    for (int dy = -radius_; dy <= radius_; ++dy)
      for (int dx = -radius_; dx <= radius_; ++dx) {
        const Eigen::Vector3d lo((dx - 0.5) * c, (dy - 0.5) * c, z * c);
        const Eigen::Vector3d hi = lo + Eigen::Vector3d::Constant(c);
        auto& list = cubes_[cubeSlot(Cell3{dx, dy, z})];
        for (size_t i = 0; i < kept.size(); ++i) {
          CubeCell cc{static_cast<int>(i), {}};
          bool any = false;
          for (size_t j = 0; j < kept[i].size(); ++j) {
            const Eigen::Vector3d q(kept[i][j].x(), kept[i][j].y(), 0.0);
            if (segmentMeetsBox(o, q, lo, hi)) {
              cc.bits[j >> 6] |= uint64_t{1} << (j & 63);
              any = true;
            }
          }
          if (any) list.push_back(cc);
        }
      }
}

int ViewRaster::cellIndex(Cell2 rel) const {
  const int x = rel.x - min_x_, y = rel.y - min_y_;
  if (x < 0 || y < 0 || x >= span_x_ || y >= span_y_) return -1;
  return cell_lookup_[x + span_x_ * y];
}

int ViewRaster::cubeSlot(Cell3 rel) const {
  if (std::abs(rel.x) > radius_ || std::abs(rel.y) > radius_ || rel.z < 0 || rel.z >= levels_)
    return -1;
  const int side = 2 * radius_ + 1;
  return (rel.x + radius_) + side * ((rel.y + radius_) + side * rel.z);
}

const ViewRaster::CellBits* ViewRaster::cubeBits(Cell3 rel, int i) const {
  const int slot = cubeSlot(rel);
  if (slot < 0) return nullptr;
  for (const CubeCell& cc : cubes_[slot])
    if (cc.cell == i) return &cc.bits;
  return nullptr;
}

void ViewRaster::objectCells(const std::vector<Cell3>& rel, std::vector<int>* out,
                             std::vector<int>* marginal, double margin) const {
  out->clear();
  if (marginal) marginal->clear();
  // At most a few cubes and cells: accumulate the hits per touched cell in a small list.
  struct Acc {
    int cell;
    CellBits bits;
  };
  Acc acc[64];
  int n = 0;
  for (const Cell3& cube : rel) {
    const int slot = cubeSlot(cube);
    if (slot < 0) continue;
    for (const CubeCell& cc : cubes_[slot]) {
      int k = 0;
      while (k < n && acc[k].cell != cc.cell) ++k;
      if (k == n) {
        if (n == 64) break;  // more cells than any object of 25 cubes touches
        acc[n++] = Acc{cc.cell, {}};
      }
      for (size_t w = 0; w < cc.bits.size(); ++w) acc[k].bits[w] |= cc.bits[w];
    }
  }
  for (int k = 0; k < n; ++k) {
    const double share = popcount(acc[k].bits) / double(cell_samples_[acc[k].cell]);
    if (popcount(acc[k].bits) >= rules_.min_cell_share * cell_samples_[acc[k].cell])
      out->push_back(acc[k].cell);
    if (marginal && std::abs(share - rules_.min_cell_share) < margin)
      marginal->push_back(acc[k].cell);
  }
  std::sort(out->begin(), out->end());
  if (marginal) std::sort(marginal->begin(), marginal->end());
}

bool ViewRaster::targetSeen(const std::vector<Cell3>& rel) const {
  std::vector<CellBits> hits(cells_.size());
  for (const Cell3& cube : rel) {
    const int slot = cubeSlot(cube);
    if (slot < 0) continue;
    for (const CubeCell& cc : cubes_[slot])
      for (size_t w = 0; w < cc.bits.size(); ++w) hits[cc.cell][w] |= cc.bits[w];
  }
  double pixels = 0.0;
  for (size_t i = 0; i < cells_.size(); ++i)
    pixels += popcount(hits[i]) * double(cell_pixels_[i]) / cell_samples_[i];
  return pixels >= rules_.min_target_pixels;
}

std::shared_ptr<const ViewRaster> sharedViewRaster(const CameraSpec& camera, double cell_size_m,
                                                   int levels, const GridDecisionRules& rules) {
  using Key = std::tuple<int, int, double, double, double, double, double, double, double, double,
                         int, double, int, int>;
  static std::mutex mutex;
  static std::map<Key, std::shared_ptr<const ViewRaster>> cache;
  const Intrinsics& K = camera.intrinsics;
  const Key key{K.width,
                K.height,
                K.fx,
                K.fy,
                K.cx,
                K.cy,
                camera.height_m,
                camera.tilt_deg,
                camera.yaw_deg,
                cell_size_m,
                levels,
                rules.min_cell_share,
                rules.min_pixels_per_cell,
                rules.min_target_pixels};
  std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  auto raster = std::make_shared<const ViewRaster>(camera, cell_size_m, levels, rules);
  if (cache.size() > 16) cache.clear();  // a long-lived process that tries many cameras
  cache.emplace(key, raster);
  return raster;
}

}  // namespace ape
