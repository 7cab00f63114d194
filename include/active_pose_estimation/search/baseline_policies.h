// Baselines for the search's moves (SearchOptions::policy), to hold the POMCP planner against.
// They see the same belief (the planner's particle filter goes on updating it) and end on the
// same terminal rule; they only choose the moves, and plan nothing.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "active_pose_estimation/core/grid.h"
#include "active_pose_estimation/core/grid_moves.h"
#include "active_pose_estimation/core/rng.h"
#include "active_pose_estimation/pomcp/hypothesis_belief.h"
#include "active_pose_estimation/pomcp/planner.h"
#include "active_pose_estimation/search/search_model.h"

namespace ape {

// The walk that confirms hypothesis h's footprint: the legal move whose view (as the model
// predicts it for h) shows the most of h's cells not yet confirmed, ties to the view whose
// cell is nearest them, then to the lower action; where no view one move away shows any, a
// move that shortens the way to the nearest. -1 when all of h's cells are confirmed.
int confirmingMove(const SearchModel& m, int hypothesis);

// The first legal move downhill on the real map's distance to the nearest view that holds a
// cell not yet known (SearchModel::viewDistance); -1 when none is downhill.
int towardsUnknownMove(const SearchModel& m);

// A legal move that shortens the way from the agent's cell to `target` (the longer axis
// first); with none (known obstacles in the way), the first legal move; -1 when there is none.
int moveTowards(const SearchModel& m, Cell2 target);

// Boustrophedon: strips of the view's width (the footprint of the view over the grid's centre)
// from the corner nearest the agent's start, row after row, each strip's centre row as far in
// as the view allows; once one footprint holds terminal_belief_share, the walk that confirms
// it (confirmingMove). With the route done and the belief not concentrated: towards the
// nearest unknown cell, else confirming the top footprint. Deterministic.
class SweepPolicy {
 public:
  explicit SweepPolicy(const SearchModel& m);
  int next(const SearchModel& m, const pomcp::BeliefSummary& belief);
  // The strips' ends in the order they are visited.
  const std::vector<Cell2>& route() const { return route_; }

 private:
  std::vector<Cell2> route_;
  size_t at_ = 0;
};

// One-step expected information gain: for each legal move, the belief's entropy over
// footprints less its expected entropy after the view, with each particle's view predicted
// noise-free (SearchModel::apparentCells, or apparentlySeen for the binary detector; a cell
// already decided counts too, since the error model keeps doubt about it); the largest gain,
// ties at random. Where no move gains anything (nothing uncertain in reach of one view) or the
// belief has concentrated: as SweepPolicy once its route is done. Myopic by design: it has no
// notion of a route, and can wander between local gains while far cells stay unseen.
class GreedyPolicy {
 public:
  explicit GreedyPolicy(uint64_t seed) : rng_(seed) {}
  int next(const SearchModel& m, const pomcp::Belief<SearchState>& belief,
           const pomcp::BeliefSummary& summary);
  // Each move's expected gain in bits; -1 for an illegal move.
  static std::array<double, kNumMoves> gains(const SearchModel& m,
                                             const pomcp::Belief<SearchState>& belief);

 private:
  Rng rng_;
};

// A searcher that knows where the target is: the walk that confirms the true footprint
// (confirmingMove of the true hypothesis), then, once its cells are confirmed and while the
// stop rules have not ended the search (the belief not yet concentrated on it), the greedy
// move. It ends on the same stop rules as every policy, so its moves are what those rules
// ask of a walker that needs no search: an upper bound on the fewest moves they allow (its
// walk is greedy, not the shortest), and the yardstick the other policies are held against.
class OraclePolicy {
 public:
  OraclePolicy(int true_hypothesis, uint64_t seed) : truth_(true_hypothesis), greedy_(seed) {}
  int next(const SearchModel& m, const pomcp::Belief<SearchState>& belief,
           const pomcp::BeliefSummary& summary);

 private:
  int truth_;
  GreedyPolicy greedy_;
};

// The hypothesis of `poses` (of `shape`) with the voxels of `truth`, a placement of that
// shape: its anchor and its orientation's canonical one (PoseSpace keeps one orientation per
// set of voxels); -1 when none has (the truth is outside the hypotheses' placements).
int findTrueHypothesis(const PoseSpace& poses, const Shape& shape, const PlacedObject& truth);

}  // namespace ape
