// The machinery that both of the package's models share: their states are an index into a
// discrete set of hypotheses (the search's object poses, the pose estimation's voxel sets),
// the agent's cell and what the simulation has seen so far. Here: that state, drawing
// hypotheses from their log-likelihoods, rebasing a particle onto the real context, and
// grouping a belief by what its hypotheses predict (the terminal test's input).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <vector>

#include "active_pose_estimation/core/rng.h"
#include "active_pose_estimation/pomcp/planner.h"

namespace ape {
namespace pomcp {

// A simulation state: the hypothesis, the agent's cell (linear index) and the cells or
// voxels observed during this simulation beyond the real map.
template <class Mask>
struct HypothesisState {
  int32_t hypothesis = 0;
  int32_t agent = 0;
  Mask seen;
};

// The particle `s` in a real context whose agent is at `agent`: the same hypothesis, nothing
// seen beyond the real map yet.
template <class State>
State rebased(const State& s, int agent) {
  State r;
  r.hypothesis = s.hypothesis;
  r.agent = agent;
  return r;
}

// Calls emit(index) n times, index drawn with probability proportional to
// exp(log_weights[index]). Weights are taken relative to the best one, so some hypothesis
// always has weight 1 (no division by zero, even when every weight is tiny or -inf).
template <class Emit>
void sampleHypotheses(const std::vector<double>& log_weights, int n, Rng& rng, Emit&& emit) {
  if (n <= 0 || log_weights.empty()) return;
  double best = -std::numeric_limits<double>::infinity();
  for (double x : log_weights) best = std::max(best, x);
  std::vector<double> cdf(log_weights.size());
  double acc = 0.0;
  for (size_t i = 0; i < log_weights.size(); ++i) {
    acc += std::isfinite(best) ? std::exp(log_weights[i] - best) : 1.0;
    cdf[i] = acc;
  }
  for (int k = 0; k < n; ++k) {
    const double u = rng.uniform01() * acc;
    const size_t i =
        std::min<size_t>(std::upper_bound(cdf.begin(), cdf.end(), u) - cdf.begin(), cdf.size() - 1);
    emit(static_cast<int>(i));
  }
}

// Appends n states at `agent` whose hypotheses are drawn from their log-likelihoods.
template <class State>
void sampleStates(const std::vector<double>& log_likelihoods, int agent, int n, Rng& rng,
                  std::vector<State>* out) {
  sampleHypotheses(log_likelihoods, n, rng, [&](int h) {
    State s;
    s.hypothesis = h;
    s.agent = agent;
    out->push_back(s);
  });
}

// A belief grouped by what its hypotheses predict (e.g. the cells they occupy), and the real
// terminal test on it. Both models' summarise() return this.
struct BeliefSummary {
  int top_hypothesis = -1;  // a hypothesis of the heaviest group
  uint64_t top_key = 0;     // that group's key
  double top_share = 0.0;   // that group's weight
  int distinct = 0;         // number of groups (distinct footprints or voxel sets)
  double entropy_bits = 0.0;
  bool terminal = false;  // the model's terminal rule holds: the phase may stop
  // What the settle rule (Episode::setSettleViews) reads; the model fills these in:
  bool concentrated = false;   // top_share is at least the terminal rule's share
  int contradicted_cells = 0;  // cells the terminal rule still waits for, reported empty
  int disputed_cells = 0;      // how many of them some view also reported as object
  bool contradicted() const { return contradicted_cells > 0; }
  int known = 0;  // cells (voxels) the real views have decided so far
  // With ErrorModel::same_colour_distractors: the object of the target's colour that the top
  // group lies on cannot be the target, since no hypothesis holds all of it (an object of
  // another shape; Episode::setRefuteViews).
  bool refuted = false;
};

// Groups the belief by key_of(hypothesis index) -> uint64_t (terminal left false). States
// must have a `hypothesis` member.
template <class State, class KeyOf>
BeliefSummary groupBelief(const Belief<State>& belief, KeyOf&& key_of) {
  BeliefSummary out;
  std::unordered_map<uint64_t, std::pair<double, int>> groups;
  for (size_t i = 0; i < belief.particles.size(); ++i) {
    const int h = belief.particles[i].hypothesis;
    auto& g = groups[key_of(h)];
    g.first += belief.weights[i];
    g.second = h;
  }
  out.distinct = static_cast<int>(groups.size());
  for (const auto& kv : groups) {
    const double p = kv.second.first;
    if (p > 0 && p < 1) out.entropy_bits -= p * std::log2(p);
    if (p > out.top_share) {
      out.top_share = p;
      out.top_hypothesis = kv.second.second;
      out.top_key = kv.first;
    }
  }
  return out;
}

}  // namespace pomcp
}  // namespace ape
