#include "active_pose_estimation/search/grid_world.h"

#include "active_pose_estimation/core/camera.h"
#include "active_pose_estimation/core/grid_moves.h"

namespace ape {

GridWorld::GridWorld(const Scene& scene, const ObjectLibrary& lib, const SearchOptions& options,
                     uint64_t noise_seed)
    : grid_(scene.grid),
      camera_(options.camera),
      error_(options.error),
      kind_(options.observation),
      truth_(scene.groundTruth2D(lib)),
      agent_(scene.agent_start),
      rng_(noise_seed) {}

bool GridWorld::move(int action, std::string* error) {
  return gridMove(grid_, agent_, action, &agent_, error);
}

SearchObservation GridWorld::observe() {
  const auto pose = cameraPoseOverCell(grid_, agent_, camera_.height_m);
  const std::vector<int> cells = visibleCells(grid_, pose, camera_.intrinsics);
  SearchObservation o;
  o.kind = kind_;
  if (kind_ == ObservationKind::kBinary) {
    bool seen = false;
    for (int c : cells) seen |= truth_[c] == CellValue::kObject;
    o.target_seen = rng_.bernoulli(error_.cell_flip_probability) ? !seen : seen;
    return o;
  }
  o.cells = cells;
  o.values.reserve(cells.size());
  for (int c : cells) o.values.push_back(error_.report(truth_[c], rng_));
  return o;
}

}  // namespace ape
