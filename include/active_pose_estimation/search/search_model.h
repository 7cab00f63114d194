// The 2D Active Visual Search POMDP (Hellwig et al. §IV-A) as a pomcp::Planner Model.
//
// State s = (map M, agent cell, believed object cells). The map is the agent's knowledge and
// the same for every particle, so the model keeps it as the real context and a simulation
// state holds only what differs: the hypothesis (an index into the PoseSpace), the agent cell
// and the cells observed during this simulation.
//
// What a view reports for a hypothesis is what the RGB camera shows (core/view_raster.h): the
// cells in which the object's pixels land, from that camera pose, including the height of
// upright placements, which makes a tall object look larger the farther it stands from the
// optical axis. A cell the real view reports as other_object may hide the target behind a
// taller object, so it is no evidence for or against a hypothesis. Every map operation is a
// bit-mask operation over precomputed camera footprints and apparent cells.
#pragma once

#include <cstdint>
#include <memory>
#include <variant>
#include <vector>

#include "active_pose_estimation/core/bit_mask.h"
#include "active_pose_estimation/core/cell_evidence.h"
#include "active_pose_estimation/core/grid.h"
#include "active_pose_estimation/core/grid_moves.h"
#include "active_pose_estimation/core/observation.h"
#include "active_pose_estimation/core/rng.h"
#include "active_pose_estimation/core/view_raster.h"
#include "active_pose_estimation/pomcp/grid_hypothesis_model.h"
#include "active_pose_estimation/pomcp/hypothesis_belief.h"
#include "active_pose_estimation/pomcp/planner.h"
#include "active_pose_estimation/search/pose_space.h"
#include "active_pose_estimation/search/rollout_policies.h"
#include "active_pose_estimation/search/search_options.h"

namespace ape {

class SearchModel : public pomcp::GridHypothesisModel<SearchModel, SearchState> {
 public:
  using Observation = SearchObservation;

  // `shared` and `poses` must outlive the model. Throws std::invalid_argument on bad options.
  SearchModel(const SharedOptions& shared, const SearchOptions& options, const PoseSpace* poses,
              Cell2 agent_start, const std::vector<Cell2>& known_blocked = {});
  SearchModel(SharedOptions&&, const SearchOptions&, const PoseSpace*, Cell2,
              const std::vector<Cell2>& = {}) = delete;  // the model keeps a reference

  // ---- the Model interface of pomcp::Planner (isLegal, rebase and sampleConsistentStates:
  // the base)
  pomcp::StepResult step(const State& s, int action, State* next, Rng& rng) const;
  int rolloutAction(const State& s, Rng& rng) const;
  double observationLogLikelihood(const State& s, int action, const Observation& o) const;
  uint64_t observationKey(const Observation& o) const;
  void commit(int action, const Observation& o);

  // ---- the pomcp::Episode interface (and the agent's cell: the base)
  // The real terminal test on a belief (SearchOptions::terminal_belief_share): one footprint
  // holds the share and (grid) each of its cells was reported as object by the last
  // terminal_confirmations views that, by the top hypothesis, show it as object, or (binary)
  // it lies in the latest view, which saw the target.
  pomcp::BeliefSummary summarise(const pomcp::Belief<State>& belief) const;

  // Rules out every hypothesis whose footprint covers or touches one of `cells`: an object of
  // the target's colour and another shape stands there (the pose phase found it; ErrorModel::
  // same_colour_distractors). The belief must then be drawn afresh (pomcp::Episode::resume).
  // The map holds the cells as blocked from then on (the hand-off tells the pose phase so).
  // Cells off the grid are ignored. Returns how many hypotheses are left.
  int excludeObject(const std::vector<Cell2>& cells);

  // ---- the real context
  const Grid2D& map() const { return map_; }
  const CellMask& footprint(int agent_index) const { return footprint_[agent_index]; }
  const std::vector<int>& footprintCells(int agent_index) const {
    return footprint_cells_[agent_index];
  }
  const PoseSpace& poses() const { return *poses_; }
  const SearchOptions& options() const { return options_; }
  const SharedOptions& shared() const { return shared_; }
  // The log-likelihood ratio of all real evidence for each hypothesis (0 = explains all):
  // every view so far, not only the latest.
  const std::vector<double>& hypothesisLogLikelihoods() const { return log_likelihood_; }
  // The cells the view from `agent_index` reports as object when hypothesis h is the truth
  // (and nothing else stands in the way); a subset of footprint(agent_index).
  CellMask apparentCells(int agent_index, int hypothesis) const;
  // The binary detector's bit for that view and hypothesis.
  bool apparentlySeen(int agent_index, int hypothesis) const;
  // The cells of that view whose predicted share lies on the threshold (within
  // SearchOptions::share_margin): what the view reports there decides nothing.
  CellMask marginalCells(int agent_index, int hypothesis) const;
  // Whether the real views confirm hypothesis h's footprint (the terminal rule's second half).
  bool footprintConfirmed(int hypothesis) const;
  // The cells touching h's footprint (PoseSpace::halo) that real views reported as the
  // target where h does not show itself, more often than empty and twice or in the latest
  // view: with ErrorModel::same_colour_distractors, another object of the target's colour
  // stands there, so h is part of it, not the target.
  int touchingTargetCells(int hypothesis) const;
  // The cells the real views have confirmed as object (terminal_confirmations in a row).
  const CellMask& confirmedCells() const { return evidence_.confirmed(); }
  const ViewRaster& raster() const { return *raster_; }

  // ---- what the rollout policies (rollout_policies.h) look at (and moves(): the base)
  // Cells of the view after `action` that neither the real map nor the simulation has seen.
  // The view the state is in has been seen, so only the strip the move adds can be new.
  int freshCellsAfter(const State& s, int action) const {
    int fresh = 0;
    for (int c : strip_[s.agent * kNumMoves + action])
      fresh += !((known_.words[c >> 6] | s.seen.words[c >> 6]) >> (c & 63) & 1u);
    return fresh;
  }
  // An object cell of the state's hypothesis not yet observed as object (in this simulation,
  // or confirmed in the real map); -1 when there is none.
  int unconfirmedObjectCell(const State& s) const;
  // The fewest moves from `agent` to a cell whose view holds a cell not yet known (0: this
  // view does; -1: none is left). Kept for the coverage policy only.
  int viewDistance(int agent) const { return view_distance_[agent]; }

 private:
  // The view of one orientation at one offset of its anchor from the camera's cell.
  struct Apparent {
    bool known = false;
    bool seen = false;              // binary
    uint32_t footprint_bits = 0;    // which of the orientation's footprint cells are among them
    std::vector<int16_t> cells;     // object cells: indices into raster().reportedCells(),
                                    // ascending (so are their linear indices)
    std::vector<int16_t> marginal;  // cells on the share threshold (options().share_margin),
                                    // object or not: no evidence either way; ascending
  };
  const Apparent& apparent(int agent_index, int hypothesis) const;
  // The grid cells of raster cells (indices into raster().reportedCells()) of the view from
  // `agent_index`; those off the grid are left out.
  CellMask gridCells(int agent_index, const std::vector<int16_t>& raster_cells) const;
  // The log-likelihood ratio of the real observation `o` (masks of its object and empty
  // cells) from `agent_index` for hypothesis h.
  double viewLogRatio(int agent_index, int hypothesis, const CellMask& object, int num_object,
                      const CellMask& empty, bool target_seen) const;

  // Recomputes view_distance_ from known_ (a breadth-first search over agent cells), for
  // the coverage rollout policy only.
  void updateViewDistance();

  const SharedOptions& shared_;
  SearchOptions options_;
  const PoseSpace* poses_;
  int num_cells_;         // the table's (per-agent arrays have cameras().size())
  GridMoves cell_moves_;  // the table cells' neighbours
  int active_words_;      // mask words that hold grid cells
  std::shared_ptr<const ViewRaster> raster_;
  std::vector<CellMask> footprint_;  // per agent cell: the cells its view reports
  std::vector<std::vector<int>> footprint_cells_;
  std::vector<std::vector<int>> strip_;  // [agent * 4 + action]: cells the move adds to the view
  std::vector<int> raster_cell_;  // [agent * raster cells + i]: cell i's linear index, -1 off grid
  int offset_lo_ = 0, offset_side_ = 0;     // anchor - camera cell range of apparent_
  mutable std::vector<Apparent> apparent_;  // [(orientation * side + dx) * side + dy]
  ErrorLogRatios log_ratios_;
  SearchRollout rollout_;

  // Real context (and the agent's cell: the base).
  Grid2D map_;
  CellMask known_;  // cells not candidate
  // Per-cell reports; a cell is confirmed object after terminal_confirmations in a row.
  CellEvidence<CellMask> evidence_;
  std::vector<double> log_likelihood_;  // per hypothesis, all views
  struct RealView {
    int agent;
    CellMask object, empty;  // the cells reported as the target, and as empty
  };
  std::vector<RealView> views_;  // grid observations, in order
  CellMask blocked_;
  CellMask excluded_;                  // excludeObject()'s cells
  bool last_view_saw_target_ = false;  // binary
  std::vector<int> view_distance_;
};

}  // namespace ape
