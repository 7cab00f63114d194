// The 2D Active Visual Search POMDP (Hellwig et al. §IV-A) as a pomcp::Planner Model.
//
// State s = (map M, agent cell, believed object cells). The map is the agent's knowledge and
// the same for every particle, so the model keeps it as the real context and a simulation
// state holds only what differs: the hypothesis (an index into the PoseSpace), the agent cell
// and the cells observed during this simulation. A simulated cell's value follows from the
// hypothesis: object where the hypothesis has its cells, else what the real map knows, else
// empty. Every map operation is a bit-mask operation over precomputed camera footprints.
#pragma once

#include <cstdint>
#include <variant>
#include <vector>

#include "active_pose_estimation/core/bit_mask.h"
#include "active_pose_estimation/core/cell_evidence.h"
#include "active_pose_estimation/core/grid.h"
#include "active_pose_estimation/core/grid_moves.h"
#include "active_pose_estimation/core/observation.h"
#include "active_pose_estimation/core/rng.h"
#include "active_pose_estimation/pomcp/grid_hypothesis_model.h"
#include "active_pose_estimation/pomcp/hypothesis_belief.h"
#include "active_pose_estimation/pomcp/planner.h"
#include "active_pose_estimation/search/pose_space.h"
#include "active_pose_estimation/search/rollout_policies.h"
#include "active_pose_estimation/search/search_options.h"

namespace ape {

using SearchState = pomcp::HypothesisState<CellMask>;

class SearchModel : public pomcp::GridHypothesisModel<SearchModel, CellMask> {
 public:
  using Observation = SearchObservation;

  // `poses` must outlive the model. Throws std::invalid_argument on bad options.
  SearchModel(const SearchOptions& options, const PoseSpace* poses, Cell2 agent_start,
              const std::vector<Cell2>& known_blocked = {});

  // ---- the Model interface of pomcp::Planner (isLegal, rebase and sampleConsistentStates:
  // the base)
  pomcp::StepResult step(const State& s, int action, State* next, Rng& rng) const;
  int rolloutAction(const State& s, Rng& rng) const;
  double observationLogLikelihood(const State& s, int action, const Observation& o) const;
  uint64_t observationKey(const Observation& o) const;
  void commit(int action, const Observation& o);

  // ---- the pomcp::Episode interface (and the agent's cell: the base)
  // The real terminal test on a belief (SearchOptions::terminal_belief_share): one footprint
  // holds the share and (grid) all its cells are confirmed object, or (binary) it lies in the
  // latest view, which saw the target.
  pomcp::BeliefSummary summarise(const pomcp::Belief<State>& belief) const;

  // ---- the real context
  const Grid2D& map() const { return map_; }
  const CellMask& footprint(int agent_index) const { return footprint_[agent_index]; }
  const std::vector<int>& footprintCells(int agent_index) const {
    return footprint_cells_[agent_index];
  }
  const PoseSpace& poses() const { return *poses_; }
  const SearchOptions& options() const { return options_; }
  // The log-likelihood ratio of all real evidence for each hypothesis (0 = explains all):
  // every report of every cell so far, not only the latest.
  std::vector<double> hypothesisLogLikelihoods() const;

  // ---- what the rollout policies (rollout_policies.h) look at (and moves(): the base)
  // Cells of the view from `agent` that neither the real map nor the simulation has seen.
  int freshCells(int agent, const State& s) const;
  // An object cell of the state's hypothesis not yet observed as object (in this simulation,
  // or confirmed in the real map); -1 when there is none.
  int unconfirmedObjectCell(const State& s) const;
  // The fewest moves from `agent` to a cell whose view holds a cell not yet known (0: this
  // view does; -1: none is left). Kept for the coverage policy only.
  int viewDistance(int agent) const { return view_distance_[agent]; }

 private:
  struct View {
    CellMask footprint;
    bool target_seen;
  };

  // Recomputes view_distance_ from known_ (a breadth-first search over agent cells), for
  // the coverage rollout policy only.
  void updateViewDistance();

  SearchOptions options_;
  const PoseSpace* poses_;
  int num_cells_;
  int active_words_;                 // mask words that hold grid cells
  std::vector<CellMask> footprint_;  // per agent cell
  std::vector<std::vector<int>> footprint_cells_;
  ErrorLogRatios log_ratios_;
  SearchRollout rollout_;

  // Real context (and the agent's cell: the base).
  Grid2D map_;
  CellMask known_;  // cells not candidate
  // Per-cell reports; a cell is confirmed object after terminal_confirmations in a row.
  CellEvidence<CellMask> evidence_;
  CellMask blocked_;
  std::vector<View> views_;  // binary evidence
  std::vector<int> view_distance_;
};

}  // namespace ape
