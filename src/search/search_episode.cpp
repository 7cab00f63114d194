#include "active_pose_estimation/search/search_episode.h"

#include <memory>
#include <stdexcept>

#include "active_pose_estimation/search/baseline_policies.h"

namespace ape {

std::vector<Cell2> maskCells(const CellMask& m, const GridSpec& grid) {
  std::vector<Cell2> out;
  m.forEach([&](int i) {
    if (i < grid.numCells()) out.push_back(grid.cell2(i));
  });
  return out;
}

SearchEpisode::SearchEpisode(const SharedOptions& shared, const SearchOptions& options,
                             const Shape& target, Cell2 start, const std::vector<Cell2>& obstacles,
                             uint64_t seed, bool plan_actions, const PlacedObject* truth) {
  if (truth && options.policy != SearchPolicy::kOracle)
    throw std::invalid_argument("search episode: only the oracle policy is given the truth");
  pomcp::PlannerOptions planner = options.planner;
  planner.seed = seed;
  poses_ = std::make_unique<PoseSpace>(target, options.placement, shared.grid, obstacles);
  model_ = std::make_unique<SearchModel>(shared, options, poses_.get(), start, obstacles);
  episode_ = std::make_unique<pomcp::Episode<SearchModel>>(model_.get(), planner, options.max_steps,
                                                           plan_actions);
  // The settle rule reads per-cell evidence (decided cells, contradicted ones), which a
  // binary view does not give; the binary terminal rule (the target in the latest view)
  // also leaves the camera over the object for the pose phase. Grid observations only.
  episode_->setSettleViews(options.observation == ObservationKind::kGrid ? options.settle_views
                                                                         : 0);
  episode_->startFromPrior();
  if (!plan_actions) return;
  SearchModel* m = model_.get();
  pomcp::Episode<SearchModel>* e = episode_.get();
  switch (options.policy) {
    case SearchPolicy::kPomcp:
      break;
    case SearchPolicy::kSweep: {
      auto sweep = std::make_shared<SweepPolicy>(*m);
      e->setPolicy([m, e, sweep] { return sweep->next(*m, e->summary()); });
      break;
    }
    case SearchPolicy::kGreedy: {
      auto greedy = std::make_shared<GreedyPolicy>(seed);
      e->setPolicy(
          [m, e, greedy] { return greedy->next(*m, e->planner().belief(), e->summary()); });
      break;
    }
    case SearchPolicy::kOracle: {
      if (!truth)
        throw std::invalid_argument(
            "search.policy: oracle needs the target's true pose, which only ape_experiment "
            "gives it (the estimators never see the truth)");
      if (truth->off_grid)
        throw std::invalid_argument(
            "search.policy: oracle walks to the true hypothesis, and a target off the grid "
            "lies between the hypotheses (not supported with continuous placements yet)");
      const int h = findTrueHypothesis(*poses_, target, *truth);
      if (h < 0)
        throw std::invalid_argument(
            "search.policy: oracle: the true pose is none of the "
            "search's hypotheses (search.placement)");
      auto oracle = std::make_shared<OraclePolicy>(h, seed);
      e->setPolicy(
          [m, e, oracle] { return oracle->next(*m, e->planner().belief(), e->summary()); });
      break;
    }
  }
}

std::vector<Cell2> SearchEpisode::estimatedCells() const {
  const int top = episode_->summary().top_hypothesis;
  if (top < 0) return {};
  return maskCells((*poses_)[top].footprint, model_->grid());
}

PlacedObject SearchEpisode::estimatedPose() const {
  const int top = episode_->summary().top_hypothesis;
  return top < 0 ? PlacedObject{} : (*poses_)[top].pose;
}

int SearchEpisode::exclude(const std::vector<Cell2>& cells) {
  const int left = model_->excludeObject(cells);
  if (left > 0) episode_->resume();
  return left;
}

SearchResult runSearchEpisode(const SharedOptions& shared, const SearchOptions& options,
                              const ObjectLibrary& lib, const Scene& scene, SearchWorld* world,
                              uint64_t seed,
                              const std::function<void(const pomcp::StepRecord&)>& on_step,
                              const std::function<void(const SearchEpisode&)>& on_end,
                              const std::function<bool()>& cancelled) {
  const std::unique_ptr<SearchEpisode> search =
      sceneSearch(shared, options, lib, scene, world->agentCell(), seed, on_step);
  pomcp::runEpisode(search->episode(), *world, cancelled);
  SearchResult result = searchResultOf(*search, scene, lib);
  if (on_end) on_end(*search);
  return result;
}

std::unique_ptr<SearchEpisode> sceneSearch(
    const SharedOptions& shared, const SearchOptions& options, const ObjectLibrary& lib,
    const Scene& scene, Cell2 start, uint64_t seed,
    const std::function<void(const pomcp::StepRecord&)>& on_step) {
  requireSameGrid(scene.grid, shared.grid, "the scene's search");
  const bool oracle = options.policy == SearchPolicy::kOracle;
  auto search = std::make_unique<SearchEpisode>(shared, options, lib.get(scene.target.object),
                                                start, scene.obstacles, seed, true,
                                                oracle ? &scene.target : nullptr);
  if (on_step) search->episode().setOnStep(on_step);
  return search;
}

SearchResult searchResultOf(const SearchEpisode& search, const Scene& scene,
                            const ObjectLibrary& lib) {
  SearchResult result;
  static_cast<pomcp::EpisodeOutcome&>(result) = pomcp::outcomeOf(search.episode());
  result.truth = scene.target.footprint(lib);
  result.truth_off_grid = scene.target.off_grid.has_value();
  result.estimate = search.estimatedCells();
  result.estimated_pose = search.estimatedPose();
  result.cell_size_m = scene.grid.cell_size_m;
  if (!result.estimated_pose.object.empty())  // none when the episode ended before a view
    result.top_error = poseError(result.estimated_pose.frame(lib, scene.grid.cell_size_m),
                                 scene.target, lib, scene.grid.cell_size_m);
  for (const Cell2& c : result.truth)
    result.truth_cells_seen += search.model().map().at(c) == CellValue::kObject;
  result.final_top_share = search.episode().summary().top_share;
  return result;
}

}  // namespace ape
