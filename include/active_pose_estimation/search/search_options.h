// Every parameter of the 2D search, in one struct, checked in one place. Loaded with the rest
// of the configuration (config/configuration.h); the commented defaults are config/ape.yaml.
#pragma once

#include <string>

#include "active_pose_estimation/core/bit_mask.h"
#include "active_pose_estimation/core/observation.h"
#include "active_pose_estimation/core/shape.h"
#include "active_pose_estimation/core/shared_options.h"
#include "active_pose_estimation/pomcp/planner.h"

namespace ape {

enum class RolloutPolicy { kRandom, kGreedyExploration, kTowardsHypothesis, kCoverage };
const char* toString(RolloutPolicy p);
RolloutPolicy rolloutPolicyFromString(const std::string& s);

// Who chooses the search's moves: the paper's POMCP planner, or a baseline on the same belief
// and terminal rule (search/baseline_policies.h), to hold the planner against.
enum class SearchPolicy { kPomcp, kSweep, kGreedy, kOracle };
const char* toString(SearchPolicy p);
SearchPolicy searchPolicyFromString(const std::string& s);

// R_2D = P_action + P_re-observe + R_terminal + R_exploration + R_discovery (paper §IV-A).
struct SearchRewards {
  double action = -1.0;       // P_action, every step
  double exploration = 2.0;   // R_exploration, per candidate cell observed (the paper's reference: 1)
  double discovery = 5.0;     // R_discovery, per object cell observed (on top of exploration)
  double reobserve = -2.0;    // P_re-observe, when a step observes no new cell
  double terminal = 100.0;    // R_terminal, on reaching a terminal state
  // Coverage shaping (not in the paper; 0 switches it off): frontier * (L(s) - L(s')),
  // where L is the number of cell edges between observed and unobserved cells. It pays for
  // views that leave the unobserved region compact and charges for views that leave thin
  // strips or holes behind, which a short-horizon planner would otherwise find out about
  // only when the budget runs out. It is the change of a potential (Ng, Harada & Russell
  // 1999) without their discount factor on L(s'): that form would also pay
  // (1 - discount) * frontier * L every step the search goes on, a bonus for dawdling.
  // With frontier > (exploration * view width + |reobserve|) / 2 a step into unobserved
  // cells (2 new frontier edges) costs more than standing still: keep it well below.
  // Grid observation only: a binary view that sees the target resolves none of its cells,
  // so the observed region's frontier says little about what is left to search.
  double frontier = 0.0;
};

// What the options of both phases hold: the planner, the rollouts and the stop rules. Each
// phase's struct sets its own defaults. What the phases share (grid, camera, error, the cell
// and voxel decisions) is not here: it is the configuration's one SharedOptions, which the
// models take beside their phase's options.
struct PhaseOptions {
  PhaseOptions() {  // config/ape.yaml explains these choices
    planner.discount = 0.90;
    planner.exploration_constant = 20.0;
    planner.reinvigoration_fraction = 0.5;
  }

  pomcp::PlannerOptions planner;
  // The rollout policy (with probability rollout_greedy_probability, else uniformly random).
  RolloutPolicy rollout_policy = RolloutPolicy::kTowardsHypothesis;
  double rollout_greedy_probability = 1.0;
  // The phase ends when one prediction (footprint, voxel set) holds at least this share of
  // the belief and its cells are confirmed (the phase's terminal rule).
  double terminal_belief_share = 0.9;
  // A cell (voxel) counts as found object after this many consecutive object reports, so
  // that a flipped cell or two cannot end a phase on a wrong pose.
  int terminal_confirmations = 2;
  // The settle rule (pomcp::Episode::setSettleViews): the phase also ends, as concluded,
  // once this many views in a row left one prediction holding terminal_belief_share, decided
  // no new cell and contradicted no other of its waiting cells. 0: off (the paper has no such
  // rule; its phases wait for every confirmation or the budget). The search applies it to
  // grid observations only: a binary view decides no cell.
  int settle_views = 6;
  int max_steps = 50;  // budget of real steps

  // Throws std::invalid_argument naming the bad field, "<phase>.<field>" for the phase's own.
  void validatePhase(const std::string& phase) const;
};

struct SearchOptions : PhaseOptions {
  SearchOptions() {  // config/ape.yaml explains these choices
    rewards.frontier = 4.0;
    rollout_policy = RolloutPolicy::kCoverage;
    terminal_confirmations = 3;
    max_steps = 100;
  }

  ObservationKind observation = ObservationKind::kGrid;
  // policy:
  //   pomcp: the planner (the paper's);
  //   sweep: boustrophedon strips of the view's width from the nearest corner; once one
  //     footprint holds terminal_belief_share, the shortest walk that confirms it;
  //   greedy: the move of the largest one-step expected information gain on the belief
  //     (noise-free predicted views); where no move gains, the same walk;
  //   oracle: knows the true pose: the walk that confirms the true footprint, then greedy
  //     moves until the belief has concentrated on it (ape_experiment only: the estimators
  //     never see the truth).
  // The baselines plan nothing: the planner's N_sim and tree are unused, its belief update
  // and the stop rules are the same.
  SearchPolicy policy = SearchPolicy::kPomcp;
  PlacementSet placement = PlacementSet::kAny;  // the pose hypotheses the belief admits
  SearchRewards rewards;
  // rollout_policy:
  //   random: uniformly random legal moves (the paper's rollouts);
  //   greedy_exploration: the move that observes the most unobserved cells (a preferred
  //     rollout in the sense of Silver & Veness 2010);
  //   towards_hypothesis: a move towards the particle's nearest unobserved object cell;
  //   coverage: greedy_exploration, and where no move observes anything new, a move along
  //     the shortest path to the nearest view that would (rather than a random one).
  // The terminal rule: one footprint holds terminal_belief_share and (grid) all its cells
  // are confirmed object, or (binary) it lies in a view that saw the target.

  // Grid observations: a cell whose predicted object share lies within this much of
  // perception.grid.min_cell_share (either side) may be reported either way by a real camera
  // (a fraction of a pixel of registration or calibration error moves it across): such a
  // report is no evidence for or against the hypothesis, and neither confirms nor breaks a
  // confirmation. 0: every cell decides (the paper's).
  double share_margin = 0.0;

  // Throws std::invalid_argument naming the bad field; also when the search model cannot
  // hold `shared`'s grid.
  void validate(const SharedOptions& shared) const;
};

}  // namespace ape
