// The part of a pomcp Model that both of the package's models share: states are a hypothesis
// index, the agent's grid cell and a mask of what the simulation has seen
// (HypothesisState); the agent moves one cell NORTH/EAST/SOUTH/WEST; fresh particles are
// drawn from the hypotheses' log-likelihoods of all real evidence; rollouts take a policy's
// move, else a random legal one. A model derives from it (CRTP) and adds what is its own:
// step(), the likelihood, the observation key, commit(), its terminal rule (summarise()) and
// hypothesisLogLikelihoods().
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "active_pose_estimation/core/grid.h"
#include "active_pose_estimation/core/grid_moves.h"
#include "active_pose_estimation/core/rng.h"
#include "active_pose_estimation/pomcp/hypothesis_belief.h"

namespace ape {
namespace pomcp {

// `StateT` has at least the members of HypothesisState (hypothesis, agent).
template <class Derived, class StateT>
class GridHypothesisModel {
 public:
  using State = StateT;
  static constexpr int kNumActions = kNumMoves;

  // ---- the Model interface of pomcp::Planner (the shared part)
  bool isLegal(const State& s, int action) const { return moves_.isLegal(s.agent, action); }
  State rebase(const State& s) const { return rebased(s, agent_); }
  void sampleConsistentStates(int n, Rng& rng, std::vector<State>* out) const {
    sampleStates(self().hypothesisLogLikelihoods(), agent_, n, rng, out);
  }

  // ---- the pomcp::Episode interface (the shared part)
  Cell2 agentCell() const { return grid_.cell2(agent_); }
  int agentIndex() const { return agent_; }
  // The camera was moved to `cell` (linear index) by something else than a planned action.
  void setAgent(int cell) {
    if (cell < 0 || cell >= grid_.numCells())
      throw std::invalid_argument("model: setAgent: cell " + std::to_string(cell) +
                                  " is off the grid");
    agent_ = cell;
  }
  const GridSpec& grid() const { return grid_; }
  const GridMoves& moves() const { return moves_; }

 protected:
  // `grid` must be valid and outlive the model (it is the configuration's shared grid);
  // throws std::invalid_argument when `start` is off it.
  GridHypothesisModel(const GridSpec& grid, Cell2 start) : grid_(grid), moves_(grid) {
    if (!grid_.contains(start))
      throw std::invalid_argument("model: the start cell is off the grid");
    agent_ = grid_.index(start);
  }

  // The agent's cell after `action` from `agent`: unchanged for -1 (a view without a move)
  // or a move off the grid.
  int after(int agent, int action) const {
    return action >= 0 && moves_.isLegal(agent, action) ? moves_.next(agent, action) : agent;
  }

  // A rollout move: with probability `p` the policy's (random when it has none, or when
  // the policy is `is_random`), else a uniformly random legal one; -1 when none is legal.
  template <class ChoosePolicyMove>
  int rolloutWith(const State& s, bool is_random, double p, Rng& rng,
                  ChoosePolicyMove&& policy_move) const {
    int legal[kNumMoves];
    const int n = moves_.legalActions(s.agent, legal);
    if (n == 0) return -1;
    int act = -1;
    if (!is_random && rng.bernoulli(p)) act = policy_move(legal, n);
    return act >= 0 ? act : legal[rng.uniformInt(n)];
  }

  int agent_ = 0;  // the real context's agent cell

 private:
  const Derived& self() const { return static_cast<const Derived&>(*this); }

  const GridSpec& grid_;
  GridMoves moves_;
};

}  // namespace pomcp
}  // namespace ape
