// The part of a pomcp Model that both of the package's models share: states are a hypothesis
// index, the agent's camera cell (an index of CameraCells: the table's cells and, for a tilted
// camera, a margin beyond them) and a mask of what the simulation has seen
// (HypothesisState); the agent moves one cell NORTH/EAST/SOUTH/WEST; fresh particles are
// drawn from the hypotheses' log-likelihoods of all real evidence; rollouts take a policy's
// move, else a random legal one. A model derives from it (CRTP) and adds what is its own:
// step(), the likelihood, the observation key, commit(), its terminal rule (summarise()) and
// hypothesisLogLikelihoods().
#pragma once

#include <stdexcept>
#include <string>
#include <utility>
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
  bool isLegal(const State& s, int action) const { return moves().isLegal(s.agent, action); }
  State rebase(const State& s) const { return rebased(s, agent_); }
  void sampleConsistentStates(int n, Rng& rng, std::vector<State>* out) const {
    sampleStates(self().hypothesisLogLikelihoods(), agent_, n, rng, out);
  }

  // ---- the pomcp::Episode interface (the shared part)
  Cell2 agentCell() const { return cameras_.cell(agent_); }
  int agentIndex() const { return agent_; }  // an index of cameras()
  // The camera was moved to `cell` by something else than a planned action.
  void setAgentCell(Cell2 cell) {
    if (!cameras_.contains(cell))
      throw std::invalid_argument("model: the camera cell (" + std::to_string(cell.x) + ", " +
                                  std::to_string(cell.y) + ") is none the camera may be over (" +
                                  cameras_.describe() + ")");
    agent_ = cameras_.index(cell);
  }
  const GridSpec& grid() const { return grid_; }
  // The cells the camera may be over, and the moves between them.
  const CameraCells& cameras() const { return cameras_; }
  const GridMoves& moves() const { return cameras_.moves(); }

 protected:
  // `grid` must be valid and outlive the model (it is the configuration's shared grid);
  // throws std::invalid_argument when `start` is none of `cameras`.
  GridHypothesisModel(const GridSpec& grid, CameraCells cameras, Cell2 start)
      : grid_(grid), cameras_(std::move(cameras)) {
    if (!cameras_.contains(start))
      throw std::invalid_argument("model: the start cell (" + std::to_string(start.x) + ", " +
                                  std::to_string(start.y) + ") is off the grid" +
                                  (cameras_.hasMargin() ? " and its margin" : ""));
    agent_ = cameras_.index(start);
  }

  // The agent's cell after `action` from `agent`: unchanged for -1 (a view without a move)
  // or a move off the grid.
  int after(int agent, int action) const {
    return action >= 0 && moves().isLegal(agent, action) ? moves().next(agent, action) : agent;
  }

  // A rollout move: with probability `p` the policy's (random when it has none, or when
  // the policy is `is_random`), else a uniformly random legal one; -1 when none is legal.
  template <class ChoosePolicyMove>
  int rolloutWith(const State& s, bool is_random, double p, Rng& rng,
                  ChoosePolicyMove&& policy_move) const {
    int legal[kNumMoves];
    const int n = moves().legalActions(s.agent, legal);
    if (n == 0) return -1;
    int act = -1;
    if (!is_random && rng.bernoulli(p)) act = policy_move(legal, n);
    return act >= 0 ? act : legal[rng.uniformInt(n)];
  }

  int agent_ = 0;  // the real context's agent cell

 private:
  const Derived& self() const { return static_cast<const Derived&>(*this); }

  const GridSpec& grid_;
  CameraCells cameras_;
};

}  // namespace pomcp
}  // namespace ape
