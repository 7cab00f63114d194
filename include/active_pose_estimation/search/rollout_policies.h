// The rollout policies of the search (the default policy of POMCP's rollouts, Silver & Veness
// 2010): small types that the SearchModel is handed (SearchOptions::rollout_policy) and asks
// for a move from a simulation state. Each returns a legal action, or -1 when it has no
// preference; the model then moves at random (SearchModel::rolloutAction).
#pragma once

#include <cstdint>
#include <variant>

#include "active_pose_estimation/core/bit_mask.h"
#include "active_pose_estimation/core/observation.h"
#include "active_pose_estimation/core/rng.h"
#include "active_pose_estimation/pomcp/hypothesis_belief.h"
#include "active_pose_estimation/search/search_options.h"

namespace ape {

class SearchModel;

// A simulation state of the search (pomcp::HypothesisState and one mask more).
struct SearchState {
  int32_t hypothesis = 0;  // index into the PoseSpace
  int32_t agent = 0;       // the camera's cell, an index of SearchModel::cameras()
  CellMask seen;           // cells this simulation's views observed (beyond the real map)
  uint32_t shown = 0;      // bit i: footprint cell i (PoseHypothesis::cells) a view of this
                           // simulation showed as object
};

// Uniformly random legal moves (the paper's rollouts): never a preference.
struct RandomRollout {
  int operator()(const SearchModel&, const SearchState&, const int*, int, Rng&) const { return -1; }
};

// The move that observes the most cells new to this simulation; ties broken at random.
struct GreedyExplorationRollout {
  int operator()(const SearchModel& m, const SearchState& s, const int* legal, int n,
                 Rng& rng) const;
};

// A move towards the particle's nearest object cell not yet observed as object.
struct TowardsHypothesisRollout {
  int operator()(const SearchModel& m, const SearchState& s, const int* legal, int n,
                 Rng& rng) const;
};

// Observe what is new next door; with nothing new there, go and find or confirm the
// particle's object; with that done, head for the nearest view of the unknown (downhill on
// SearchModel::viewDistance). A binary view that sees the target resolves none of its cells,
// so "new cells" mean little there: the binary search only heads for the hypothesis.
struct CoverageRollout {
  bool grid_observation = true;
  int operator()(const SearchModel& m, const SearchState& s, const int* legal, int n,
                 Rng& rng) const;
};

using SearchRollout = std::variant<RandomRollout, GreedyExplorationRollout,
                                   TowardsHypothesisRollout, CoverageRollout>;
SearchRollout makeSearchRollout(RolloutPolicy policy, ObservationKind observation);

}  // namespace ape
