// A generic POMCP planner (Silver & Veness, "Monte-Carlo Planning in Large POMDPs", NIPS 2010)
// with a weighted particle belief, as used by both halves of Hellwig et al.'s hierarchy.
//
// A Model supplies (checked at compile time, see pomcp::IsModel below; SearchModel and
// PoseModel are the package's two, and test/test_planner_toy.cpp has a small one):
//
//   using State;                       // a simulation state; cheap to copy
//   using Observation;                 // a real observation
//   static constexpr int kNumActions;
//   bool isLegal(const State&, int action) const;
//   // The black-box generative model G(s, a) -> (s', o, r): writes s', returns o's key,
//   // the reward and whether s' is terminal.
//   StepResult step(const State& s, int action, State* next, Rng& rng) const;
//   int rolloutAction(const State& s, Rng& rng) const;   // the rollout policy; -1: none legal
//   // The model's real context: what the agent knows (the map, its cell, the evidence). The
//   // belief update weighs particles relative to it and then advances it:
//   double observationLogLikelihood(const State& s, int action, const Observation& o) const;
//                                      // log P(o | s, a) - log P(o | perfect match): <= 0
//   uint64_t observationKey(const Observation& o) const;  // the key step() would give o
//   void commit(int action, const Observation& o);       // advance the real context
//   State rebase(const State& s) const;                   // a particle in the new context
//   void sampleConsistentStates(int n, Rng& rng, std::vector<State>* out) const;
//                                      // draws from the states consistent with the context
//
// The tree lives in two node pools: planning appends, and the real step copies the subtree
// under the taken action and the received observation into the other pool (tree reuse), so
// the rest is dropped in O(1) without freeing nodes one by one.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "active_pose_estimation/core/rng.h"

namespace ape {
namespace pomcp {

struct StepResult {
  uint64_t observation_key = 0;
  double reward = 0.0;
  bool terminal = false;
};

struct PlannerOptions {
  int num_simulations = 200;       // N_sim per planning step (used when time_budget_ms is 0)
  double time_budget_ms = 0.0;     // > 0: simulate until this much time has passed instead
  int num_particles = 200;         // K
  double discount = 0.95;
  int max_depth = 30;
  double exploration_constant = 10.0;  // UCB1 c
  bool reuse_tree = true;
  // The real action: the root action with the highest value (Silver & Veness), or with the
  // most simulations (robust when values are close: less switching between targets).
  bool select_by_visits = false;
  // Share of the particles replaced each real step by fresh draws from the states consistent
  // with the real context (keeps the belief from collapsing on a wrong hypothesis).
  double reinvigoration_fraction = 0.05;
  // When the best particle's log-likelihood ratio falls below this, the belief is rebuilt
  // from the consistent states entirely (log(1e-3): every particle is at least two error-
  // model mismatches away from the observation).
  double reinvigoration_log_ratio = -6.9;
  uint64_t seed = 1;

  // Throws std::invalid_argument naming the bad field.
  void validate() const {
    auto fail = [](const std::string& f, const std::string& why) {
      throw std::invalid_argument("planner." + f + ": " + why);
    };
    // Each test fails for NaN. An infinite time budget would plan forever; N_sim must be >= 1
    // also when a time budget replaces it, so that a 0 there is never read as "no limit".
    if (num_simulations < 1) fail("num_simulations", "must be >= 1");
    if (!(time_budget_ms >= 0.0 && std::isfinite(time_budget_ms)))
      fail("time_budget_ms", "must be 0 (plan num_simulations) or a finite number > 0");
    if (num_particles < 1) fail("num_particles", "must be >= 1");
    if (!(discount > 0.0 && discount <= 1.0)) fail("discount", "must be in (0, 1]");
    if (max_depth < 1) fail("max_depth", "must be >= 1");
    if (!(exploration_constant >= 0.0 && std::isfinite(exploration_constant)))
      fail("exploration_constant", "must be a finite number >= 0");
    if (!(reinvigoration_fraction >= 0.0 && reinvigoration_fraction <= 1.0))
      fail("reinvigoration_fraction", "must be in [0, 1]");
    if (!(reinvigoration_log_ratio <= 0.0 && std::isfinite(reinvigoration_log_ratio)))
      fail("reinvigoration_log_ratio", "must be a finite number <= 0");
  }
};

// Statistics of one planning step.
struct PlanStats {
  int simulations = 0;
  int tree_nodes = 0;
  double elapsed_ms = 0.0;
  double root_value = 0.0;
};

// Statistics of one belief update.
struct UpdateStats {
  int consistent = 0;       // particles whose generated observation matched exactly
  int reinvigorated = 0;    // particles drawn fresh from the consistent states
  bool rebuilt = false;     // the whole belief was rebuilt (no particle explained o)
  bool tree_reused = false;
  double best_log_ratio = 0.0;
};

// The Model requirements above as a compile-time check.
template <class M, class = void>
struct IsModel : std::false_type {};
template <class M>
struct IsModel<
    M,
    std::void_t<
        typename M::State, typename M::Observation, decltype(M::kNumActions),
        std::enable_if_t<std::is_same_v<decltype(std::declval<const M&>().isLegal(
                                            std::declval<const typename M::State&>(), 0)),
                                        bool>>,
        std::enable_if_t<
            std::is_same_v<decltype(std::declval<const M&>().step(
                               std::declval<const typename M::State&>(), 0,
                               std::declval<typename M::State*>(), std::declval<Rng&>())),
                           StepResult>>,
        std::enable_if_t<
            std::is_same_v<decltype(std::declval<const M&>().rolloutAction(
                               std::declval<const typename M::State&>(), std::declval<Rng&>())),
                           int>>,
        std::enable_if_t<std::is_same_v<decltype(std::declval<const M&>().observationLogLikelihood(
                                            std::declval<const typename M::State&>(), 0,
                                            std::declval<const typename M::Observation&>())),
                                        double>>,
        std::enable_if_t<std::is_same_v<decltype(std::declval<const M&>().observationKey(
                                            std::declval<const typename M::Observation&>())),
                                        uint64_t>>,
        decltype(std::declval<M&>().commit(0, std::declval<const typename M::Observation&>())),
        std::enable_if_t<std::is_same_v<decltype(std::declval<const M&>().rebase(
                                            std::declval<const typename M::State&>())),
                                        typename M::State>>,
        decltype(std::declval<const M&>().sampleConsistentStates(
            0, std::declval<Rng&>(), std::declval<std::vector<typename M::State>*>()))>>
    : std::true_type {};

template <class State>
struct Belief {
  std::vector<State> particles;
  std::vector<double> weights;  // normalised, same length as particles
};

template <class Model>
class Planner {
  static_assert(IsModel<Model>::value,
                "pomcp::Planner<Model>: Model lacks a member of the Model interface (planner.h)");

 public:
  using State = typename Model::State;
  using Observation = typename Model::Observation;
  static constexpr int kNumActions = Model::kNumActions;

  Planner(Model* model, const PlannerOptions& options)
      : model_(model), options_(options), rng_(options.seed) {
    options_.validate();
    resetTree();
  }

  const PlannerOptions& options() const { return options_; }
  const Belief<State>& belief() const { return belief_; }
  const Model& model() const { return *model_; }
  Rng& rng() { return rng_; }
  const PlanStats& lastPlanStats() const { return plan_stats_; }

  // Starts from K draws of the model's consistent states (the prior).
  void initialiseBelief() {
    belief_.particles.clear();
    model_->sampleConsistentStates(options_.num_particles, rng_, &belief_.particles);
    if (belief_.particles.empty())
      throw std::runtime_error("planner: the model has no state consistent with its context");
    equalWeights();
    resetTree();
  }

  // Starts from a given belief (e.g. handed over from another planner); weights are kept.
  void setBelief(Belief<State> belief) {
    if (belief.particles.empty()) throw std::invalid_argument("planner: empty belief");
    if (belief.weights.size() != belief.particles.size()) {
      belief.weights.assign(belief.particles.size(), 1.0 / belief.particles.size());
    }
    normalise(&belief.weights);
    belief_ = std::move(belief);
    resetTree();
  }

  // The real context's agent was moved by something other than a planned action (the model
  // already knows where it is): every particle is rebased onto it and the tree is dropped.
  void relocate() {
    for (State& s : belief_.particles) s = model_->rebase(s);
    resetTree();
  }

  // Runs N_sim simulations (or the time budget) from the current belief; returns the action
  // with the highest value at the root. Throws when no action is legal.
  int plan() {
    const auto start = std::chrono::steady_clock::now();
    if (belief_.particles.empty()) throw std::logic_error("planner: plan() before a belief");
    ensureRootExpanded(belief_.particles.front());
    int sims = 0;
    State state;
    for (;;) {
      if (options_.time_budget_ms > 0) {
        if ((sims & 15) == 0 && elapsedMs(start) >= options_.time_budget_ms && sims > 0) break;
      } else if (sims >= options_.num_simulations) {
        break;
      }
      state = belief_.particles[sampleParticle()];
      simulate(state, root_, 0);
      ++sims;
    }
    const int best = greedyAction(root_);
    if (best < 0) throw std::runtime_error("planner: no legal action at the root");
    plan_stats_.simulations = sims;
    plan_stats_.tree_nodes = static_cast<int>(obs_nodes_.size());
    plan_stats_.elapsed_ms = elapsedMs(start);
    plan_stats_.root_value = action_nodes_[obs_nodes_[root_].first_action + best].value;
    return best;
  }

  // Per-action statistics at the root: visit counts and values (for tests and display).
  std::vector<std::pair<int, double>> rootActionStats() const {
    std::vector<std::pair<int, double>> out;
    const ObsNode& r = obs_nodes_[root_];
    if (r.first_action < 0) return out;
    for (int a = 0; a < kNumActions; ++a) {
      const ActionNode& an = action_nodes_[r.first_action + a];
      out.emplace_back(an.visits, an.value);
    }
    return out;
  }

  // The belief update after the real action `action` (a negative action: an observation
  // without moving) and the real observation `obs`: weight each particle by the error model's
  // likelihood, advance the model's real context, re-invigorate, resample K, reuse the tree.
  UpdateStats update(int action, const Observation& obs) {
    UpdateStats stats;
    const int n = static_cast<int>(belief_.particles.size());
    log_w_.resize(n);
    double best = -std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i) {
      const double lr = model_->observationLogLikelihood(belief_.particles[i], action, obs);
      const double w = belief_.weights[i];
      log_w_[i] = (w > 0.0) ? lr + std::log(w) : -std::numeric_limits<double>::infinity();
      if (lr == 0.0) ++stats.consistent;
      if (lr > best) best = lr;
    }
    stats.best_log_ratio = best;
    const uint64_t key = model_->observationKey(obs);
    model_->commit(action, obs);

    const int K = options_.num_particles;
    std::vector<State> next;
    next.reserve(K);
    const bool rebuild = !(best >= options_.reinvigoration_log_ratio);  // also NaN / -inf
    if (!rebuild) {
      // Normalise in log space (no division by zero: the best finite weight becomes 1).
      double max_lw = -std::numeric_limits<double>::infinity();
      for (double lw : log_w_) max_lw = std::max(max_lw, lw);
      weights_.resize(n);
      for (int i = 0; i < n; ++i) weights_[i] = std::exp(log_w_[i] - max_lw);
      const int fresh = static_cast<int>(std::lround(options_.reinvigoration_fraction * K));
      systematicResample(weights_, K - fresh, &next);
      for (State& s : next) s = model_->rebase(s);
      if (fresh > 0) {
        const size_t before = next.size();
        model_->sampleConsistentStates(fresh, rng_, &next);
        stats.reinvigorated = static_cast<int>(next.size() - before);
      }
    }
    if (next.empty()) {
      stats.rebuilt = true;
      model_->sampleConsistentStates(K, rng_, &next);
      stats.reinvigorated = static_cast<int>(next.size());
      if (next.empty())
        throw std::runtime_error("planner: no state is consistent with the real context");
    }
    belief_.particles = std::move(next);
    equalWeights();

    stats.tree_reused = options_.reuse_tree && action >= 0 && reuseSubtree(action, key);
    if (!stats.tree_reused) resetTree();
    return stats;
  }

 private:
  struct ActionNode {
    double value = 0.0;
    int visits = 0;
    int first_child = -1;  // obs node list
    bool legal = false;
  };
  struct ObsNode {
    uint64_t key = 0;
    int visits = 0;
    int first_action = -1;  // kNumActions consecutive action nodes, -1 until expanded
    int next_sibling = -1;
  };

  static double elapsedMs(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
        .count();
  }

  static void normalise(std::vector<double>* w) {
    double sum = 0.0;
    for (double x : *w) sum += (x > 0.0 && std::isfinite(x)) ? x : 0.0;
    if (!(sum > 0.0)) {
      w->assign(w->size(), 1.0 / w->size());
      return;
    }
    for (double& x : *w) x = (x > 0.0 && std::isfinite(x)) ? x / sum : 0.0;
  }

  void equalWeights() {
    belief_.weights.assign(belief_.particles.size(), 1.0 / belief_.particles.size());
  }

  int sampleParticle() {
    return static_cast<int>(rng_.uniformInt(static_cast<uint32_t>(belief_.particles.size())));
  }

  // Systematic resampling of `count` particles from unnormalised weights (sum > 0).
  void systematicResample(const std::vector<double>& w, int count, std::vector<State>* out) {
    if (count <= 0) return;
    double sum = 0.0;
    for (double x : w) sum += x;
    if (!(sum > 0.0) || !std::isfinite(sum)) return;
    const double stepw = sum / count;
    double u = rng_.uniform01() * stepw;
    double acc = w[0];
    size_t i = 0;
    for (int k = 0; k < count; ++k) {
      while (u > acc && i + 1 < w.size()) acc += w[++i];
      out->push_back(belief_.particles[i]);
      u += stepw;
    }
  }

  void resetTree() {
    obs_nodes_.clear();
    action_nodes_.clear();
    obs_nodes_.push_back(ObsNode{});
    root_ = 0;
  }

  void expand(int node, const State& s) {
    obs_nodes_[node].first_action = static_cast<int>(action_nodes_.size());
    for (int a = 0; a < kNumActions; ++a) {
      ActionNode an;
      an.legal = model_->isLegal(s, a);
      action_nodes_.push_back(an);
    }
  }

  void ensureRootExpanded(const State& s) {
    if (obs_nodes_[root_].first_action < 0) expand(root_, s);
  }

  int ucbAction(int node) {
    const ObsNode& on = obs_nodes_[node];
    const double log_n = std::log(static_cast<double>(std::max(on.visits, 1)));
    int best = -1;
    double best_score = -std::numeric_limits<double>::infinity();
    for (int a = 0; a < kNumActions; ++a) {
      const ActionNode& an = action_nodes_[on.first_action + a];
      if (!an.legal) continue;
      if (an.visits == 0) return a;  // try every action once first
      const double score =
          an.value + options_.exploration_constant * std::sqrt(log_n / an.visits);
      if (score > best_score) {
        best_score = score;
        best = a;
      }
    }
    return best;
  }

  int greedyAction(int node) const {
    const ObsNode& on = obs_nodes_[node];
    int best = -1;
    double best_value = -std::numeric_limits<double>::infinity();
    int best_visits = -1;
    for (int a = 0; a < kNumActions; ++a) {
      const ActionNode& an = action_nodes_[on.first_action + a];
      if (!an.legal) continue;
      // Unvisited actions rank last; ties go to the other criterion.
      const double v = an.visits > 0 ? an.value : -std::numeric_limits<double>::infinity();
      const bool better =
          options_.select_by_visits
              ? (an.visits > best_visits || (an.visits == best_visits && v > best_value))
              : (v > best_value || (v == best_value && an.visits > best_visits));
      if (best < 0 || better) {
        best = a;
        best_value = v;
        best_visits = an.visits;
      }
    }
    return best;
  }

  int findOrAddChild(int action_node, uint64_t key, bool* created) {
    int c = action_nodes_[action_node].first_child;
    while (c >= 0) {
      if (obs_nodes_[c].key == key) {
        *created = false;
        return c;
      }
      c = obs_nodes_[c].next_sibling;
    }
    ObsNode on;
    on.key = key;
    on.next_sibling = action_nodes_[action_node].first_child;
    obs_nodes_.push_back(on);
    const int idx = static_cast<int>(obs_nodes_.size()) - 1;
    action_nodes_[action_node].first_child = idx;
    *created = true;
    return idx;
  }

  double rollout(const State& start, int depth) {
    double ret = 0.0;
    double disc = 1.0;
    // Two buffers in turn: the step writes the next state, and no state is copied.
    State buffers[2] = {start, State{}};
    int cur = 0;
    for (; depth < options_.max_depth; ++depth) {
      const int a = model_->rolloutAction(buffers[cur], rng_);
      if (a < 0) break;
      const StepResult r = model_->step(buffers[cur], a, &buffers[1 - cur], rng_);
      ret += disc * r.reward;
      if (r.terminal) break;
      disc *= options_.discount;
      cur = 1 - cur;
    }
    return ret;
  }

  double simulate(const State& s, int node, int depth) {
    if (depth >= options_.max_depth) return 0.0;
    if (obs_nodes_[node].first_action < 0) expand(node, s);
    const int a = ucbAction(node);
    if (a < 0) return 0.0;
    State next;
    const StepResult r = model_->step(s, a, &next, rng_);
    double ret = r.reward;
    const int an_idx = obs_nodes_[node].first_action + a;
    if (!r.terminal) {
      bool created = false;
      const int child = findOrAddChild(an_idx, r.observation_key, &created);
      if (created) {
        ++obs_nodes_[child].visits;
        ret += options_.discount * rollout(next, depth + 1);
      } else {
        ret += options_.discount * simulate(next, child, depth + 1);
      }
    }
    ++obs_nodes_[node].visits;
    ActionNode& an = action_nodes_[an_idx];  // re-fetch: the pools may have grown
    ++an.visits;
    an.value += (ret - an.value) / an.visits;
    return ret;
  }

  // Moves the subtree under (root, action, key) into the spare pools; false if absent.
  bool reuseSubtree(int action, uint64_t key) {
    const ObsNode& r = obs_nodes_[root_];
    if (r.first_action < 0) return false;
    int c = action_nodes_[r.first_action + action].first_child;
    while (c >= 0 && obs_nodes_[c].key != key) c = obs_nodes_[c].next_sibling;
    if (c < 0) return false;
    spare_obs_.clear();
    spare_actions_.clear();
    spare_obs_.push_back(ObsNode{});
    copySubtree(c, 0);
    obs_nodes_.swap(spare_obs_);
    action_nodes_.swap(spare_actions_);
    root_ = 0;
    return true;
  }

  void copySubtree(int from, int to) {
    const ObsNode src = obs_nodes_[from];
    spare_obs_[to].key = src.key;
    spare_obs_[to].visits = src.visits;
    spare_obs_[to].next_sibling = -1;
    if (src.first_action < 0) return;
    const int first = static_cast<int>(spare_actions_.size());
    spare_obs_[to].first_action = first;
    for (int a = 0; a < kNumActions; ++a) {
      ActionNode an = action_nodes_[src.first_action + a];
      an.first_child = -1;
      spare_actions_.push_back(an);
    }
    for (int a = 0; a < kNumActions; ++a) {
      int c = action_nodes_[src.first_action + a].first_child;
      while (c >= 0) {
        spare_obs_.push_back(ObsNode{});
        const int idx = static_cast<int>(spare_obs_.size()) - 1;
        spare_obs_[idx].next_sibling = spare_actions_[first + a].first_child;
        spare_actions_[first + a].first_child = idx;
        const int keep_sibling = spare_obs_[idx].next_sibling;
        copySubtree(c, idx);
        spare_obs_[idx].next_sibling = keep_sibling;
        c = obs_nodes_[c].next_sibling;
      }
    }
  }

  Model* model_;
  PlannerOptions options_;
  Rng rng_;
  Belief<State> belief_;
  std::vector<ObsNode> obs_nodes_, spare_obs_;
  std::vector<ActionNode> action_nodes_, spare_actions_;
  int root_ = 0;
  PlanStats plan_stats_;
  std::vector<double> log_w_, weights_;
};

}  // namespace pomcp
}  // namespace ape
