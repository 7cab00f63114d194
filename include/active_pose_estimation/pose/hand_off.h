// The belief hand-off from the search to the pose estimation (Hellwig et al. §IV-B): every 2D
// particle becomes the 3D particles consistent with it (the same footprint: every placement
// and orientation that casts it), its weight shared among them. BeliefHandOff is exactly what
// the BeliefArray message carries.
#pragma once

#include <string>
#include <vector>

#include "active_pose_estimation/pose/pose_model.h"
#include "active_pose_estimation/search/search_episode.h"

namespace ape {

struct HandOffParticle {
  double weight = 0.0;
  PlacedObject pose;  // the 2D hypothesis (its orientation fixes the footprint)
};

struct BeliefHandOff {
  std::string object;
  GridSpec grid;
  Grid2D map;  // the search's map
  Cell2 agent;
  std::vector<HandOffParticle> particles;
};

// The search's belief as a hand-off (serialisable).
BeliefHandOff makeHandOff(const SearchModel& model, const pomcp::Belief<SearchState>& belief);
inline BeliefHandOff makeHandOff(const SearchEpisode& search) {
  return makeHandOff(search.model(), search.episode().planner().belief());
}

// The 3D belief: for each 2D particle, every pose of `poses` with the same footprint, with the
// particle's weight shared equally; normalised. Particles whose footprint no 3D pose casts are
// dropped; throws std::runtime_error when none is left.
pomcp::Belief<PoseState> handOffBelief(const BeliefHandOff& handoff, const PoseSpace3D& poses,
                                       int agent_index);

// A prior log-likelihood for each 3D pose from the search's map: its footprint's cells that
// the search saw empty count against it; for re-invigoration in the pose phase.
std::vector<double> footprintLogPrior(const BeliefHandOff& handoff, const PoseSpace3D& poses,
                                      const ErrorModel& error);

}  // namespace ape
