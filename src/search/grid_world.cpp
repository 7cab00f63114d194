#include "active_pose_estimation/search/grid_world.h"

#include "active_pose_estimation/core/camera.h"

namespace ape {

GridWorld::GridWorld(const Scene& scene, const ObjectLibrary& lib, const SearchOptions& options,
                     uint64_t noise_seed)
    : grid_(scene.grid),
      camera_(options.camera),
      error_(options.error),
      truth_(scene.groundTruth2D(lib)),
      agent_(scene.agent_start),
      rng_(noise_seed) {}

bool GridWorld::move(int action, std::string* error) {
  if (action < 0 || action >= kNumMoves) {
    if (error) *error = "unknown action " + std::to_string(action);
    return false;
  }
  const Cell2 n = moveCell(agent_, action);
  if (!grid_.contains(n)) {
    if (error)
      *error = std::string(actionName(action)) + " from (" + std::to_string(agent_.x) + ", " +
               std::to_string(agent_.y) + ") leaves the grid";
    return false;
  }
  agent_ = n;
  return true;
}

SearchObservation GridWorld::observe(ObservationKind kind) {
  const auto pose = cameraPoseOverCell(grid_, agent_, camera_.height_m);
  const std::vector<int> cells = visibleCells(grid_, pose, camera_.intrinsics);
  SearchObservation o;
  o.kind = kind;
  const double e = error_.cell_flip_probability;
  if (kind == ObservationKind::kBinary) {
    bool seen = false;
    for (int c : cells) seen |= truth_[c] == CellValue::kObject;
    o.target_seen = rng_.bernoulli(e) ? !seen : seen;
    return o;
  }
  static const CellValue kObservable[3] = {CellValue::kEmpty, CellValue::kObject,
                                           CellValue::kOtherObject};
  o.cells = cells;
  o.values.reserve(cells.size());
  for (int c : cells) {
    CellValue v = truth_[c];
    if (v != CellValue::kBlocked && rng_.bernoulli(e)) {
      // One of the other two observable classes, uniformly.
      int k = 0;
      while (kObservable[k] != v) ++k;
      v = kObservable[(k + 1 + rng_.uniformInt(2)) % 3];
    }
    o.values.push_back(v);
  }
  return o;
}

}  // namespace ape
