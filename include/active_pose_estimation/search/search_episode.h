// One search episode: plan, move, observe, update, until the belief is terminal or the
// step budget is spent. The headless experiment, the main command and the tests share it.
#pragma once

#include <functional>
#include <vector>

#include "active_pose_estimation/core/object_library.h"
#include "active_pose_estimation/core/scene.h"
#include "active_pose_estimation/pomcp/planner.h"
#include "active_pose_estimation/search/grid_world.h"
#include "active_pose_estimation/search/search_model.h"

namespace ape {

using SearchPlanner = pomcp::Planner<SearchModel>;

struct SearchStepRecord {
  int step = 0;            // 1-based; 0 is the initial observation
  int action = -1;         // -1 for the initial observation
  Cell2 agent;             // after the step
  int consistent = 0;      // particles whose prediction matched the observation exactly
  int reinvigorated = 0;   // particles drawn fresh
  bool rebuilt = false;    // the belief was rebuilt from the map
  int distinct_footprints = 0;
  double top_share = 0.0;
  double entropy_bits = 0.0;
  double planning_ms = 0.0;
  int simulations = 0;
};

struct SearchResult {
  bool terminal = false;  // the belief reached the terminal test within the budget
  bool success = false;   // terminal, and the believed footprint equals the true one
  int steps = 0;          // real moves made
  std::vector<Cell2> estimate;  // the believed footprint
  std::vector<Cell2> truth;     // the true footprint
  PlacedObject estimated_pose;  // the top hypothesis
  std::vector<double> planning_ms;
  int truth_cells_seen = 0;     // true footprint cells that the final map holds as object
  double final_top_share = 0.0; // the belief share of the believed footprint at the end
  std::string error;      // a refused move, if the episode stopped on one
};

// Runs an episode of the scene's target in `world`. `seed` seeds the planner.
// `on_end` sees the model and the final belief (e.g. to hand the belief over).
SearchResult runSearchEpisode(
    const SearchOptions& options, const ObjectLibrary& lib, const Scene& scene,
    SearchWorld* world, uint64_t seed,
    const std::function<void(const SearchStepRecord&)>& on_step = {},
    const std::function<void(const SearchModel&, const pomcp::Belief<SearchState>&)>& on_end = {});

// The cells of a mask as sorted cells.
std::vector<Cell2> maskCells(const CellMask& m, const GridSpec& grid);

}  // namespace ape
