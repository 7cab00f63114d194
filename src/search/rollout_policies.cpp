#include "active_pose_estimation/search/rollout_policies.h"

#include "active_pose_estimation/search/search_model.h"

namespace ape {

int GreedyExplorationRollout::operator()(const SearchModel& m, const SearchState& s,
                                         const int* legal, int n, Rng& rng) const {
  int best[kNumMoves], nb = 0, best_new = 0;
  for (int k = 0; k < n; ++k) {
    const int fresh = m.freshCellsAfter(s, legal[k]);
    if (fresh > best_new) {
      best_new = fresh;
      nb = 0;
    }
    if (fresh == best_new && fresh > 0) best[nb++] = legal[k];
  }
  return nb > 0 ? best[rng.uniformInt(nb)] : -1;
}

int TowardsHypothesisRollout::operator()(const SearchModel& m, const SearchState& s, const int*,
                                         int, Rng&) const {
  const int target = m.unconfirmedObjectCell(s);
  return target < 0 ? -1
                    : m.cameras().towards(s.agent, m.cameras().toSee(m.grid().cell2(target)));
}

int CoverageRollout::operator()(const SearchModel& m, const SearchState& s, const int* legal, int n,
                                Rng& rng) const {
  int act = grid_observation ? GreedyExplorationRollout{}(m, s, legal, n, rng) : -1;
  if (act < 0) act = TowardsHypothesisRollout{}(m, s, legal, n, rng);
  if (act >= 0) return act;
  // Downhill on the real map's distance to the nearest view that holds an unknown cell
  // (cells this simulation has seen may still draw it); -1 at the bottom.
  const int here = m.viewDistance(s.agent);
  int down[kNumMoves], nd = 0;
  for (int k = 0; k < n; ++k) {
    const int d = m.viewDistance(m.moves().next(s.agent, legal[k]));
    if (d >= 0 && d < here) down[nd++] = legal[k];
  }
  return nd > 0 ? down[rng.uniformInt(nd)] : -1;
}

SearchRollout makeSearchRollout(RolloutPolicy policy, ObservationKind observation) {
  switch (policy) {
    case RolloutPolicy::kRandom:
      return RandomRollout{};
    case RolloutPolicy::kGreedyExploration:
      return GreedyExplorationRollout{};
    case RolloutPolicy::kTowardsHypothesis:
      return TowardsHypothesisRollout{};
    case RolloutPolicy::kCoverage:
      return CoverageRollout{observation == ObservationKind::kGrid};
  }
  return RandomRollout{};
}

}  // namespace ape
