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

// The most particles a hand-off may carry (a search's belief has K, config planner.num_particles;
// the 3D belief multiplies each by the poses sharing its footprint).
constexpr size_t kMaxHandOffParticles = 100000;

// Checks a hand-off from outside (a message) before it is trusted: the object is in `lib`, the
// grid is `grid`, the map has its size, the agent is on it, at most kMaxHandOffParticles
// particles, each of the object with an orientation of 0..7, finite weight >= 0 and every voxel
// on the grid, and the weights do not sum to 0. Throws std::invalid_argument naming the field
// ("particles[3].anchor: ...").
void validateHandOff(const BeliefHandOff& handoff, const ObjectLibrary& lib, const GridSpec& grid);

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
// the search saw empty count against it, and a cell it holds as blocked rules it out; for
// re-invigoration in the pose phase.
std::vector<double> footprintLogPrior(const BeliefHandOff& handoff, const PoseSpace3D& poses,
                                      const ErrorModel& error);

}  // namespace ape
