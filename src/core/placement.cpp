// The geometry of a placed object: its frame, its cubes, and, off the grid, the cells it
// covers (doc/design.md section 2). Units: cells.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include "active_pose_estimation/core/scene.h"

namespace ape {

namespace {

constexpr double kEps = 1e-9;

// The corners of a glyph cell's cube in the glyph frame (flat: rows along y; upright: along z).
Eigen::Vector3d glyphCorner(const Cell2& g, Placement placement, int k) {
  const double a = g.x + (k & 1), b = g.y + ((k >> 1) & 1), w = (k >> 2) & 1;
  return placement == Placement::kFlat ? Eigen::Vector3d(a, b, w) : Eigen::Vector3d(a, w, b);
}

Eigen::Vector3d glyphCubeCentre(const Cell2& g, Placement placement) {
  return placement == Placement::kFlat ? Eigen::Vector3d(g.x + 0.5, g.y + 0.5, 0.5)
                                       : Eigen::Vector3d(g.x + 0.5, 0.5, g.y + 0.5);
}

// The glyph's cubes' box in the glyph frame.
void glyphBox(const Shape& shape, Placement placement, Eigen::Vector3d* lo, Eigen::Vector3d* hi) {
  *lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  *hi = -*lo;
  for (const Cell2& g : shape.glyphCells())
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d c = glyphCorner(g, placement, k);
      *lo = lo->cwiseMin(c);
      *hi = hi->cwiseMax(c);
    }
}

// The area of the unit square centred at (px, py), turned by yaw, inside cell (i, j).
double squareInCell(double px, double py, double cos_yaw, double sin_yaw, int i, int j) {
  std::vector<Eigen::Vector2d> poly;
  for (int k = 0; k < 4; ++k) {
    const double u = (k == 0 || k == 3) ? -0.5 : 0.5, v = k < 2 ? -0.5 : 0.5;
    poly.emplace_back(px + cos_yaw * u - sin_yaw * v, py + sin_yaw * u + cos_yaw * v);
  }
  // Sutherland-Hodgman against the cell's four sides: keep axis a's coordinate s * x >= s * b.
  auto clip = [&](int axis, double bound, double sign) {
    std::vector<Eigen::Vector2d> out;
    for (size_t n = 0; n < poly.size(); ++n) {
      const Eigen::Vector2d& p = poly[n];
      const Eigen::Vector2d& q = poly[(n + 1) % poly.size()];
      const double dp = sign * (p[axis] - bound), dq = sign * (q[axis] - bound);
      if (dp >= 0) out.push_back(p);
      if ((dp >= 0) != (dq >= 0)) out.push_back(p + (q - p) * (dp / (dp - dq)));
    }
    poly.swap(out);
  };
  clip(0, i, 1.0);
  clip(0, i + 1, -1.0);
  clip(1, j, 1.0);
  clip(1, j + 1, -1.0);
  double area = 0.0;
  for (size_t n = 0; n < poly.size(); ++n) {
    const Eigen::Vector2d& p = poly[n];
    const Eigen::Vector2d& q = poly[(n + 1) % poly.size()];
    area += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * std::abs(area);
}

// The area each (cell, level) holds of the object's cubes.
std::map<Cell3, double> coverage(const PlacedObject& p, const ObjectLibrary& lib) {
  const double yaw = p.cubeYawRad(), cy = std::cos(yaw), sy = std::sin(yaw);
  std::map<Cell3, double> area;
  for (const Eigen::Vector3d& c : p.cubeCentres(lib)) {
    const int z = static_cast<int>(std::floor(c.z()));
    const int x0 = static_cast<int>(std::floor(c.x() - 0.71)),
              x1 = static_cast<int>(std::floor(c.x() + 0.71));
    const int y0 = static_cast<int>(std::floor(c.y() - 0.71)),
              y1 = static_cast<int>(std::floor(c.y() + 0.71));
    for (int j = y0; j <= y1; ++j)
      for (int i = x0; i <= x1; ++i) {
        const double a = squareInCell(c.x(), c.y(), cy, sy, i, j);
        if (a > kEps) area[Cell3{i, j, z}] += a;
      }
  }
  return area;
}

std::vector<Cell2> sortedColumns(const std::vector<Cell3>& cells) {
  std::vector<Cell2> out;
  for (const Cell3& v : cells) {
    const Cell2 c{v.x, v.y};
    if (std::find(out.begin(), out.end(), c) == out.end()) out.push_back(c);
  }
  std::sort(out.begin(), out.end(),
            [](const Cell2& a, const Cell2& b) { return a.y != b.y ? a.y < b.y : a.x < b.x; });
  return out;
}

}  // namespace

Eigen::Isometry3d PlacedObject::frame(const ObjectLibrary& lib, double cell_size_m) const {
  if (!(cell_size_m > 0))
    throw std::invalid_argument("PlacedObject::frame: cell_size_m must be > 0");
  const Shape& shape = lib.get(object);
  if (orientation < 0 || orientation >= Shape::kNumOrientations)
    throw std::invalid_argument("PlacedObject: orientation " + std::to_string(orientation) +
                                " (0..7)");
  const Orientation& ori = shape.orientation(orientation);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (off_grid) {
    Eigen::Vector3d lo, hi;
    glyphBox(shape, ori.placement, &lo, &hi);
    T.linear() = Eigen::AngleAxisd(off_grid->yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d centre(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()), lo.z());
    T.translation() =
        cell_size_m * (Eigen::Vector3d(off_grid->cx, off_grid->cy, 0.0) - T.linear() * centre);
    return T;
  }
  // Exact quarter turns: no rounding noise in the poses of the discrete hypotheses.
  Eigen::Matrix3d R = Eigen::AngleAxisd(ori.yaw_quarter_turns * M_PI / 2, Eigen::Vector3d::UnitZ())
                          .toRotationMatrix();
  R = R.array().round().matrix();
  // The rotated cubes normalised to a zero minimum are the orientation's cells; the anchor
  // moves them to the pose.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  for (const Cell2& g : shape.glyphCells())
    for (int k = 0; k < 8; ++k) lo = lo.cwiseMin(R * glyphCorner(g, ori.placement, k));
  T.linear() = R;
  T.translation() = cell_size_m * (Eigen::Vector3d(anchor.x, anchor.y, 0.0) - lo);
  return T;
}

std::vector<Eigen::Vector3d> PlacedObject::cubeCentres(const ObjectLibrary& lib) const {
  std::vector<Eigen::Vector3d> out;
  if (!off_grid) {
    for (const Cell3& v : voxels(lib)) out.emplace_back(v.x + 0.5, v.y + 0.5, v.z + 0.5);
    return out;
  }
  const Shape& shape = lib.get(object);
  const Placement placement = shape.orientation(orientation).placement;
  const Eigen::Isometry3d T = frame(lib);
  for (const Cell2& g : shape.glyphCells()) out.push_back(T * glyphCubeCentre(g, placement));
  return out;
}

std::vector<Cell3> PlacedObject::voxels(const ObjectLibrary& lib) const {
  std::vector<Cell3> out;
  if (off_grid) {
    for (const auto& kv : coverage(*this, lib))
      if (kv.second >= 0.5 - kEps) out.push_back(kv.first);
    return out;  // sorted (std::map over Cell3's order)
  }
  const Orientation& o = lib.get(object).orientation(orientation);
  out.reserve(o.cells.size());
  for (const Cell3& c : o.cells) out.push_back(Cell3{c.x + anchor.x, c.y + anchor.y, c.z});
  return out;
}

std::vector<Cell2> PlacedObject::footprint(const ObjectLibrary& lib) const {
  return sortedColumns(voxels(lib));
}

std::vector<Cell2> PlacedObject::touchedCells(const ObjectLibrary& lib) const {
  if (!off_grid) return footprint(lib);
  std::vector<Cell3> cells;
  for (const auto& kv : coverage(*this, lib))
    if (kv.second > 1e-6) cells.push_back(kv.first);
  return sortedColumns(cells);
}

bool PlacedObject::withinGrid(const ObjectLibrary& lib, const GridSpec& grid) const {
  const double yaw = cubeYawRad(), c = std::cos(yaw), s = std::sin(yaw);
  // A unit square turned by yaw reaches this far from its centre along x and y.
  const double reach = 0.5 * (std::abs(c) + std::abs(s));
  for (const Eigen::Vector3d& p : cubeCentres(lib)) {
    if (p.x() - reach < -kEps || p.x() + reach > grid.width + kEps) return false;
    if (p.y() - reach < -kEps || p.y() + reach > grid.height + kEps) return false;
    if (p.z() - 0.5 < -kEps || p.z() + 0.5 > grid.levels + kEps) return false;
  }
  return true;
}

PlacedObject placeOffGrid(const std::string& object, Placement placement, const OffGridPose& pose,
                          const ObjectLibrary& lib) {
  if (!lib.contains(object)) throw std::invalid_argument("unknown object '" + object + "'");
  if (!std::isfinite(pose.cx) || !std::isfinite(pose.cy) || !std::isfinite(pose.yaw_rad))
    throw std::invalid_argument("an off-grid pose must be finite");
  // Far beyond any grid (its cells are counted in ints): refused before anything is rounded.
  constexpr double kFar = 1e6;
  if (std::abs(pose.cx) > kFar || std::abs(pose.cy) > kFar || std::abs(pose.yaw_rad) > kFar)
    throw std::invalid_argument("an off-grid pose must lie within 1e6 cells (and radians)");
  PlacedObject p;
  p.object = object;
  const long quarter = std::lround(pose.yaw_rad / (M_PI / 2));
  p.orientation =
      (placement == Placement::kFlat ? 0 : 4) + static_cast<int>(((quarter % 4) + 4) % 4);
  const Cell3 extent = lib.get(object).orientation(p.orientation).extent;
  p.anchor = Cell2{static_cast<int>(std::lround(pose.cx - 0.5 * extent.x)),
                   static_cast<int>(std::lround(pose.cy - 0.5 * extent.y))};
  p.off_grid = pose;
  return p;
}

bool randomOffGridPlacement(const Shape& shape, PlacementSet placement, const GridSpec& grid,
                            const std::vector<bool>& occupied, Rng& rng, const ObjectLibrary& lib,
                            PlacedObject* out, int tries,
                            const std::function<bool(const PlacedObject&)>& accept) {
  const bool upright_fits = shape.orientation(4).extent.z <= grid.levels;
  for (int t = 0; t < tries; ++t) {
    Placement rest = Placement::kFlat;
    if (placement == PlacementSet::kUpright) rest = Placement::kUpright;
    if (placement == PlacementSet::kAny && rng.bernoulli(0.5)) rest = Placement::kUpright;
    const double yaw = 2.0 * M_PI * rng.uniform01();
    const double cx = grid.width * rng.uniform01(), cy = grid.height * rng.uniform01();
    if (rest == Placement::kUpright && !upright_fits) continue;
    const PlacedObject p = placeOffGrid(shape.name(), rest, OffGridPose{cx, cy, yaw}, lib);
    if (!p.withinGrid(lib, grid)) continue;
    bool free = true;
    for (const Cell2& c : p.touchedCells(lib)) free = free && !occupied[grid.index(c)];
    if (!free || (accept && !accept(p))) continue;
    const std::string colour = out->colour;  // the draw gives the pose only
    *out = p;
    out->colour = colour;
    return true;
  }
  return false;
}

PoseError poseError(const Eigen::Isometry3d& estimate, const PlacedObject& truth,
                    const ObjectLibrary& lib, double cell_size_m) {
  // The object's symmetries: the frames of the orientations with the same cubes as the
  // truth's (as one grid pose), relative to its own frame.
  PlacedObject grid_pose = truth;
  grid_pose.off_grid.reset();
  grid_pose.anchor = Cell2{0, 0};
  std::vector<Cell3> want = grid_pose.voxels(lib);
  std::sort(want.begin(), want.end());
  const Eigen::Isometry3d own = grid_pose.frame(lib, cell_size_m);
  const Eigen::Isometry3d T_truth = truth.frame(lib, cell_size_m);
  // The centroid of the cubes, in the object frame (the same in every symmetric frame).
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const Cell3& v : want)
    centroid += cell_size_m * Eigen::Vector3d(v.x + 0.5, v.y + 0.5, v.z + 0.5);
  centroid = own.inverse() * (centroid / static_cast<double>(want.size()));
  PoseError best;
  bool found = false;
  for (int o = 0; o < Shape::kNumOrientations; ++o) {
    PlacedObject alt = grid_pose;
    alt.orientation = o;
    std::vector<Cell3> got = alt.voxels(lib);
    std::sort(got.begin(), got.end());
    if (got != want) continue;
    const Eigen::Isometry3d T = T_truth * own.inverse() * alt.frame(lib, cell_size_m);
    PoseError e;
    e.translation_m = (estimate * centroid - T * centroid).norm();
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

}  // namespace ape
