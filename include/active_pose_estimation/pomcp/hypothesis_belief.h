// Helpers for models whose states carry an index into a discrete set of hypotheses (the
// search's footprints, the pose estimation's voxel sets): drawing hypotheses from their
// log-likelihoods, and grouping a belief by what the hypotheses predict.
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
    const size_t i = std::min<size_t>(std::upper_bound(cdf.begin(), cdf.end(), u) - cdf.begin(),
                                      cdf.size() - 1);
    emit(static_cast<int>(i));
  }
}

// A belief grouped by a key of its hypotheses (e.g. the hash of the cells they occupy).
struct HypothesisGroups {
  int top_hypothesis = -1;  // a hypothesis of the heaviest group
  double top_share = 0.0;   // that group's weight
  int distinct = 0;         // number of groups
  double entropy_bits = 0.0;
};

// key_of(hypothesis index) -> uint64_t. States must have a `hypothesis` member.
template <class State, class KeyOf>
HypothesisGroups groupBelief(const Belief<State>& belief, KeyOf&& key_of) {
  HypothesisGroups out;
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
    }
  }
  return out;
}

}  // namespace pomcp
}  // namespace ape
