// Every parameter of the 2D search, in one struct, loaded once from YAML and checked.
// The commented defaults are in config/search.yaml (SPEC §1, the reference scenario).
#pragma once

#include <string>

#include "active_pose_estimation/core/bit_mask.h"
#include "active_pose_estimation/core/camera.h"
#include "active_pose_estimation/core/grid.h"
#include "active_pose_estimation/core/shape.h"
#include "active_pose_estimation/pomcp/planner.h"

namespace ape {

enum class ObservationKind { kGrid, kBinary };
enum class RolloutPolicy { kRandom, kGreedyExploration, kTowardsHypothesis };
const char* toString(RolloutPolicy p);
RolloutPolicy rolloutPolicyFromString(const std::string& s);
const char* toString(ObservationKind k);
ObservationKind observationKindFromString(const std::string& s);  // "grid" | "binary"

// R_2D = P_action + P_re-observe + R_terminal + R_exploration + R_discovery (paper §IV-A).
struct SearchRewards {
  double action = -1.0;       // P_action, every step
  double exploration = 2.0;   // R_exploration, per candidate cell observed (SPEC: 1)
  double discovery = 5.0;     // R_discovery, per object cell observed (on top of exploration)
  double reobserve = -2.0;    // P_re-observe, when a step observes no new cell
  double terminal = 100.0;    // R_terminal, on reaching a terminal state
};

// The per-cell error model of observations: a cell is reported as one of the other
// observable classes (empty, object, other_object), uniformly, with this probability.
struct ErrorModel {
  double cell_flip_probability = 0.03;
  int num_classes = 3;
};

struct SearchOptions {
  SearchOptions() {  // config/search.yaml explains both choices
    planner.discount = 0.90;
    planner.reinvigoration_fraction = 0.5;
  }

  GridSpec grid;
  CameraSpec camera;
  ObservationKind observation = ObservationKind::kGrid;
  PlacementSet placement = PlacementSet::kFlat;  // the pose hypotheses the belief admits
  SearchRewards rewards;
  ErrorModel error;
  pomcp::PlannerOptions planner;
  // Rollout policy (with probability rollout_greedy_probability, else uniformly random):
  //   random: uniformly random legal moves (the paper's rollouts);
  //   greedy_exploration: the move that observes the most unobserved cells (a preferred
  //     rollout in the sense of Silver & Veness 2010);
  //   towards_hypothesis: a move towards the particle's nearest unobserved object cell.
  RolloutPolicy rollout_policy = RolloutPolicy::kTowardsHypothesis;
  double rollout_greedy_probability = 1.0;
  // The search ends when one footprint holds at least this share of the belief and (grid)
  // all its cells are observed as object, or (binary) it lies in a view that saw the target.
  double terminal_belief_share = 0.9;
  // A cell counts as found object after this many consecutive observations as object, so
  // that two flipped cells in one view cannot end the search on a wrong footprint.
  int terminal_confirmations = 2;
  int max_steps = 100;

  // Throws std::invalid_argument naming the bad field.
  void validate() const;
};

// Loads options from a YAML file; missing keys keep their defaults, unknown keys and bad
// values throw std::runtime_error "<file>: <section.key>: <problem>".
SearchOptions loadSearchOptionsFile(const std::string& path);
SearchOptions loadSearchOptionsString(const std::string& yaml,
                                      const std::string& origin = "<string>");

}  // namespace ape
