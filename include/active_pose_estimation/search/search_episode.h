// A search episode and what it owns (the pose hypotheses of the target, the model, the
// stepper), as the headless experiment, the tests and search_node all build it; and the whole
// episode in a world, for the headless callers.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "active_pose_estimation/core/object_library.h"
#include "active_pose_estimation/core/scene.h"
#include "active_pose_estimation/pomcp/episode.h"
#include "active_pose_estimation/pomcp/planner.h"
#include "active_pose_estimation/search/search_model.h"

namespace ape {

using SearchPlanner = pomcp::Planner<SearchModel>;
using SearchWorld = pomcp::EpisodeWorld<SearchObservation>;

class SearchEpisode {
 public:
  // The search for `target` (options.placement's poses, none covering an obstacle) from
  // `start`, planner seeded by `seed`; the belief starts from the uniform prior. Passive
  // (plan_actions false): views are used as they come, nothing is planned. `truth`, the
  // target's true placement, is for the oracle policy only (options.policy kOracle needs it;
  // every other policy is given none). `shared` must outlive the episode. Throws
  // std::invalid_argument for bad options, a target that fits nowhere, or an oracle without
  // a truth among the hypotheses.
  SearchEpisode(const SharedOptions& shared, const SearchOptions& options, const Shape& target,
                Cell2 start, const std::vector<Cell2>& obstacles, uint64_t seed,
                bool plan_actions = true, const PlacedObject* truth = nullptr);
  SearchEpisode(SharedOptions&&, const SearchOptions&, const Shape&, Cell2,
                const std::vector<Cell2>&, uint64_t, bool = true,
                const PlacedObject* = nullptr) = delete;

  pomcp::Decision observe(const SearchObservation& o, Cell2 agent) {
    return episode_->observe(o, agent);
  }
  pomcp::Episode<SearchModel>& episode() { return *episode_; }
  const pomcp::Episode<SearchModel>& episode() const { return *episode_; }
  const SearchModel& model() const { return *model_; }
  const PoseSpace& poses() const { return *poses_; }

  // Rules out an object of the target's colour and another shape at `cells`
  // (SearchModel::excludeObject) and resumes the ended episode from a fresh belief
  // (pomcp::Episode::resume). Returns the hypotheses left; with none it does not resume.
  int exclude(const std::vector<Cell2>& cells);

  // The footprint holding the most belief (sorted cells) and a pose that casts it; empty
  // before the first view.
  std::vector<Cell2> estimatedCells() const;
  PlacedObject estimatedPose() const;

 private:
  std::unique_ptr<PoseSpace> poses_;
  std::unique_ptr<SearchModel> model_;
  std::unique_ptr<pomcp::Episode<SearchModel>> episode_;
};

struct SearchResult : pomcp::EpisodeOutcome {
  std::vector<Cell2> estimate;   // the believed footprint
  std::vector<Cell2> truth;      // the true footprint (off the grid: the cells it covers)
  bool truth_off_grid = false;   // the target lies off the grid
  PlacedObject estimated_pose;   // the top hypothesis
  PoseError top_error;           // its pose against the truth's (ape::poseError); 0 with none
  double cell_size_m = 0.0;      // the grid's
  int truth_cells_seen = 0;      // true footprint cells that the final map holds as object
  double final_top_share = 0.0;  // the belief share of the believed footprint at the end
};

// The search for the scene's target from `start` (the scene lies on shared.grid, else
// std::invalid_argument), planner seeded by `seed`, with `on_step` when given; the oracle
// policy is given the truth. runSearchEpisode and runHierarchy start theirs here. Throws as
// SearchEpisode's constructor.
std::unique_ptr<SearchEpisode> sceneSearch(
    const SharedOptions& shared, const SearchOptions& options, const ObjectLibrary& lib,
    const Scene& scene, Cell2 start, uint64_t seed,
    const std::function<void(const pomcp::StepRecord&)>& on_step = {});

// Runs an episode of the scene's target in `world` (which starts where the scene says; the
// scene lies on shared.grid, else std::invalid_argument). `seed` seeds the planner. `on_step`
// sees every step; `on_end` the finished episode (e.g. to hand the belief over); `cancelled`
// can end it between steps (pomcp::runEpisode). Whether it succeeded is the hierarchy's
// judgement (hierarchy/success.h).
SearchResult runSearchEpisode(const SharedOptions& shared, const SearchOptions& options,
                              const ObjectLibrary& lib, const Scene& scene, SearchWorld* world,
                              uint64_t seed,
                              const std::function<void(const pomcp::StepRecord&)>& on_step = {},
                              const std::function<void(const SearchEpisode&)>& on_end = {},
                              const std::function<bool()>& cancelled = {});

// What a search episode (ended) says about the scene's target: its outcome, estimate and
// truth, as runSearchEpisode() returns it.
SearchResult searchResultOf(const SearchEpisode& search, const Scene& scene,
                            const ObjectLibrary& lib);

// The cells of a mask as sorted cells.
std::vector<Cell2> maskCells(const CellMask& m, const GridSpec& grid);

}  // namespace ape
