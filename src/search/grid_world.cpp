#include "active_pose_estimation/search/grid_world.h"

#include <array>
#include <cmath>
#include <limits>

#include "active_pose_estimation/core/camera.h"
#include "active_pose_estimation/core/grid_moves.h"
#include "active_pose_estimation/core/ray_box.h"

namespace ape {

GridWorld::GridWorld(const Scene& scene, const ObjectLibrary& lib, const SharedOptions& shared,
                     ObservationKind kind, uint64_t noise_seed)
    : shared_(shared),
      grid_(shared.grid),
      cameras_(cameraCells(shared.grid, shared.camera)),
      kind_(kind),
      truth_(scene.groundTruth2D(lib)),
      agent_(scene.agent_start),
      rng_(noise_seed) {
  requireSameGrid(scene.grid, shared.grid, "GridWorld");
  const double c = grid_.cell_size_m;
  auto cubes = [&](const PlacedObject& p, CellValue value) {  // on the grid or off it
    for (const Eigen::Vector3d& centre : p.cubeCentres(lib))
      boxes_.push_back(Box{c * centre, Eigen::Vector3d::Constant(0.5 * c), p.cubeYawRad(), value});
  };
  cubes(scene.target, CellValue::kObject);
  for (const auto& d : scene.distractors)  // as its colour shows it
    cubes(d, d.targetColoured() ? CellValue::kObject : CellValue::kOtherObject);
  for (const Cell2& o : scene.obstacles)  // a column as tall as the voxel levels
    boxes_.push_back(Box{grid_.cellCentre(o) + Eigen::Vector3d(0.0, 0.0, 0.5 * grid_.levels * c),
                         Eigen::Vector3d(0.5 * c, 0.5 * c, 0.5 * grid_.levels * c), 0.0,
                         CellValue::kOtherObject});
}

bool GridWorld::move(int action, std::string* error) {
  return cameras_.move(agent_, action, &agent_, error);
}

SearchObservation GridWorld::exact(Cell2 agent) const {
  const Intrinsics& K = shared_.camera.intrinsics;
  const Eigen::Isometry3d pose = cameraPoseOverCell(grid_, agent, shared_.camera);
  const std::vector<int> cells = visibleCells(grid_, pose, K);
  std::vector<int> slot(grid_.numCells(), -1);
  for (size_t i = 0; i < cells.size(); ++i) slot[cells[i]] = static_cast<int>(i);
  // The boxes a ray of this view can meet: those over the cells around it.
  const double c = grid_.cell_size_m;
  const Eigen::Vector3d o = pose.translation();
  double reach = 0.0;
  for (int cell : cells)
    reach =
        std::max(reach, (grid_.cellCentre(grid_.cell2(cell)) - o).head<2>().cwiseAbs().maxCoeff());
  reach += c;
  std::vector<const Box*> near;
  for (const Box& b : boxes_) {
    const Eigen::Vector3d& mid = b.centre;
    if (std::abs(mid.x() - o.x()) <= reach + c && std::abs(mid.y() - o.y()) <= reach + c)
      near.push_back(&b);
  }
  std::vector<std::array<int, 3>> counts(cells.size(), {0, 0, 0});  // table, target, other
  const Eigen::Matrix3d R = pose.linear();
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width; ++u) {
      const Eigen::Vector3d d =
          R * Eigen::Vector3d((u + 0.5 - K.cx) / K.fx, (v + 0.5 - K.cy) / K.fy, 1.0);
      if (!(d.z() < -1e-12)) continue;
      const double t_table = -o.z() / d.z();
      const Eigen::Vector3d q = o + t_table * d;
      const std::optional<Cell2> cell = grid_.cellAt(q);
      if (!cell) continue;
      const int s = slot[grid_.index(*cell)];
      if (s < 0) continue;
      double best = std::numeric_limits<double>::infinity();
      CellValue hit = CellValue::kEmpty;
      for (const Box* b : near) {
        const auto t = rayBoxEntry(o, d, b->centre, b->half, b->yaw_rad, 0.0, t_table);
        if (t && t->first < best) {
          best = t->first;
          hit = b->value;
        }
      }
      ++counts[s][hit == CellValue::kObject ? 1 : hit == CellValue::kOtherObject ? 2 : 0];
    }
  SearchObservation obs;
  obs.kind = kind_;
  if (kind_ == ObservationKind::kBinary) {
    int target = 0;
    for (const auto& k : counts) target += k[1];
    obs.target_seen = target >= shared_.grid_rules.min_target_pixels;
    return obs;
  }
  for (size_t i = 0; i < cells.size(); ++i) {
    const int total = counts[i][0] + counts[i][1] + counts[i][2];
    if (total < shared_.grid_rules.min_pixels_per_cell) continue;
    const int target = counts[i][1], other = counts[i][2];
    CellValue value = CellValue::kEmpty;
    if (target >= other && target >= shared_.grid_rules.min_cell_share * total)
      value = CellValue::kObject;
    else if (other > target && other >= shared_.grid_rules.min_cell_share * total)
      value = CellValue::kOtherObject;
    obs.cells.push_back(cells[i]);
    obs.values.push_back(value);
  }
  return obs;
}

SearchObservation GridWorld::observe() {
  SearchObservation o = exact(agent_);
  if (o.kind == ObservationKind::kBinary) {
    if (rng_.bernoulli(shared_.error.cell_flip_probability)) o.target_seen = !o.target_seen;
    return o;
  }
  for (CellValue& v : o.values) v = shared_.error.report(v, rng_);
  return o;
}

}  // namespace ape
