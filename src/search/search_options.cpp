#include "active_pose_estimation/search/search_options.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "active_pose_estimation/core/enum_names.h"

namespace ape {

const char* toString(RolloutPolicy p) {
  switch (p) {
    case RolloutPolicy::kRandom: return "random";
    case RolloutPolicy::kGreedyExploration: return "greedy_exploration";
    case RolloutPolicy::kTowardsHypothesis: return "towards_hypothesis";
    case RolloutPolicy::kCoverage: return "coverage";
  }
  return "?";
}

RolloutPolicy rolloutPolicyFromString(const std::string& s) {
  return enumFromName(s,
                      {RolloutPolicy::kRandom, RolloutPolicy::kGreedyExploration,
                       RolloutPolicy::kTowardsHypothesis, RolloutPolicy::kCoverage},
                      "rollout policy");
}

const char* toString(SearchPolicy p) {
  switch (p) {
    case SearchPolicy::kPomcp: return "pomcp";
    case SearchPolicy::kSweep: return "sweep";
    case SearchPolicy::kGreedy: return "greedy";
    case SearchPolicy::kOracle: return "oracle";
  }
  return "?";
}

SearchPolicy searchPolicyFromString(const std::string& s) {
  return enumFromName(
      s, {SearchPolicy::kPomcp, SearchPolicy::kSweep, SearchPolicy::kGreedy, SearchPolicy::kOracle},
      "search policy");
}

void PhaseOptions::validatePhase(const std::string& phase) const {
  try {
    planner.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(phase + "." + e.what());
  }
  auto fail = [&](const std::string& field, const std::string& why) {
    throw std::invalid_argument(phase + "." + field + ": " + why);
  };
  if (!(rollout_greedy_probability >= 0.0 && rollout_greedy_probability <= 1.0))
    fail("rollout_greedy_probability", "must be in [0, 1]");
  if (!(terminal_belief_share > 0.0 && terminal_belief_share <= 1.0))
    fail("terminal_belief_share", "must be in (0, 1]");
  if (terminal_confirmations < 1) fail("terminal_confirmations", "must be >= 1");
  if (settle_views < 0) fail("settle_views", "must be >= 0 (0: off)");
  if (max_steps < 1) fail("max_steps", "must be >= 1");
}

void SearchOptions::validate(const SharedOptions& shared) const {
  validatePhase("search");
  if (!(share_margin >= 0.0 && share_margin < 0.5))
    throw std::invalid_argument("search.share_margin: must be in [0, 0.5)");
  if (shared.grid.numCells() > CellMask::kCapacity)
    throw std::invalid_argument("grid: width * height must be at most " +
                                std::to_string(CellMask::kCapacity) + " cells");
  const std::pair<const char*, double> named[] = {
      {"action", rewards.action},       {"exploration", rewards.exploration},
      {"discovery", rewards.discovery}, {"reobserve", rewards.reobserve},
      {"terminal", rewards.terminal},   {"frontier", rewards.frontier}};
  for (const auto& [name, r] : named)
    if (!std::isfinite(r))
      throw std::invalid_argument(std::string("search.rewards.") + name + ": must be finite");
}

}  // namespace ape
