#include "active_pose_estimation/search/search_episode.h"

namespace ape {

std::vector<Cell2> maskCells(const CellMask& m, const GridSpec& grid) {
  std::vector<Cell2> out;
  m.forEach([&](int i) {
    if (i < grid.numCells()) out.push_back(grid.cell2(i));
  });
  return out;
}

SearchResult runSearchEpisode(
    const SearchOptions& options, const ObjectLibrary& lib, const Scene& scene,
    SearchWorld* world, uint64_t seed, const std::function<void(const SearchStepRecord&)>& on_step,
    const std::function<void(const SearchModel&, const pomcp::Belief<SearchState>&)>& on_end) {
  SearchOptions opt = options;
  opt.grid = scene.grid;
  opt.planner.seed = seed;
  const Shape& shape = lib.get(scene.target.object);
  const PoseSpace poses(shape, opt.placement, opt.grid, scene.obstacles);
  SearchModel model(opt, &poses, world->agentCell(), scene.obstacles);
  SearchPlanner planner(&model, opt.planner);
  planner.initialiseBelief();

  SearchResult result;
  result.truth = scene.target.footprint(lib);

  auto record = [&](int step, int action, const pomcp::UpdateStats& u, double ms, int sims) {
    const auto sum = model.summarise(planner.belief());
    if (on_step) {
      SearchStepRecord r;
      r.step = step;
      r.action = action;
      r.agent = model.agentCell();
      r.consistent = u.consistent;
      r.reinvigorated = u.reinvigorated;
      r.rebuilt = u.rebuilt;
      r.distinct_footprints = sum.distinct_footprints;
      r.top_share = sum.top_share;
      r.entropy_bits = sum.entropy_bits;
      r.planning_ms = ms;
      r.simulations = sims;
      on_step(r);
    }
    return sum;
  };

  auto summary = record(0, -1, planner.update(-1, world->observe(opt.observation)), 0.0, 0);
  while (!summary.terminal && result.steps < opt.max_steps) {
    const int action = planner.plan();
    const auto& ps = planner.lastPlanStats();
    result.planning_ms.push_back(ps.elapsed_ms);
    std::string error;
    if (!world->move(action, &error)) {
      result.error = error;
      break;
    }
    ++result.steps;
    const auto u = planner.update(action, world->observe(opt.observation));
    summary = record(result.steps, action, u, ps.elapsed_ms, ps.simulations);
  }
  result.terminal = summary.terminal;
  if (summary.top_hypothesis >= 0) {
    result.estimate = maskCells(summary.top_footprint, opt.grid);
    result.estimated_pose = poses[summary.top_hypothesis].pose;
  }
  for (const Cell2& c : result.truth)
    result.truth_cells_seen += model.map().at(c) == CellValue::kObject;
  result.final_top_share = summary.top_share;
  result.success = result.terminal && result.estimate == result.truth;
  if (on_end) on_end(model, planner.belief());
  return result;
}

}  // namespace ape
