#include "active_pose_estimation/search/search_options.h"

#include <cmath>
#include <stdexcept>

#include "active_pose_estimation/core/yaml_util.h"

namespace ape {

const char* toString(ObservationKind k) { return k == ObservationKind::kGrid ? "grid" : "binary"; }

ObservationKind observationKindFromString(const std::string& s) {
  if (s == "grid") return ObservationKind::kGrid;
  if (s == "binary") return ObservationKind::kBinary;
  throw std::invalid_argument("unknown observation '" + s + "' (grid, binary)");
}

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
  for (auto p : {RolloutPolicy::kRandom, RolloutPolicy::kGreedyExploration,
                 RolloutPolicy::kTowardsHypothesis, RolloutPolicy::kCoverage})
    if (s == toString(p)) return p;
  throw std::invalid_argument("unknown rollout policy '" + s +
                              "' (random, greedy_exploration, towards_hypothesis, coverage)");
}

void SearchOptions::validate() const {
  grid.validate();
  if (grid.numCells() > CellMask::kCapacity)
    throw std::invalid_argument("grid: width * height must be at most " +
                                std::to_string(CellMask::kCapacity) + " cells");
  camera.intrinsics.validate();
  if (!(camera.height_m > 0)) throw std::invalid_argument("camera.height_m: must be > 0");
  planner.validate();
  if (!(error.cell_flip_probability >= 0.0 && error.cell_flip_probability < 0.5))
    throw std::invalid_argument("error.cell_flip_probability: must be in [0, 0.5)");
  if (error.num_classes < 2) throw std::invalid_argument("error.num_classes: must be >= 2");
  if (!(terminal_belief_share > 0.0 && terminal_belief_share <= 1.0))
    throw std::invalid_argument("search.terminal_belief_share: must be in (0, 1]");
  if (!(rollout_greedy_probability >= 0.0 && rollout_greedy_probability <= 1.0))
    throw std::invalid_argument("search.rollout_greedy_probability: must be in [0, 1]");
  if (terminal_confirmations < 1)
    throw std::invalid_argument("search.terminal_confirmations: must be >= 1");
  if (max_steps < 1) throw std::invalid_argument("search.max_steps: must be >= 1");
  for (double r : {rewards.action, rewards.exploration, rewards.discovery, rewards.reobserve,
                   rewards.terminal, rewards.frontier})
    if (!std::isfinite(r)) throw std::invalid_argument("rewards: every reward must be finite");
}

namespace {

void readOptions(const YAML::Node& root, const std::string& origin, SearchOptions* o) {
  if (!root || root.IsNull()) return;
  checkKeys(root, {"grid", "camera", "observation", "rewards", "error", "planner", "search"}, "",
            origin);
  if (const YAML::Node g = root["grid"]) {
    checkKeys(g, {"width", "height", "levels", "cell_size_m"}, "grid", origin);
    readField(g, "width", "grid", origin, &o->grid.width);
    readField(g, "height", "grid", origin, &o->grid.height);
    readField(g, "levels", "grid", origin, &o->grid.levels);
    readField(g, "cell_size_m", "grid", origin, &o->grid.cell_size_m);
  }
  o->camera = referenceCamera(o->grid);
  if (const YAML::Node c = root["camera"]) {
    checkKeys(c, {"width_px", "height_px", "fov_x_deg", "height_m"}, "camera", origin);
    int w = o->camera.intrinsics.width, h = o->camera.intrinsics.height;
    double fov_deg = 2.0 * std::atan(0.5 * w / o->camera.intrinsics.fx) * 180.0 / M_PI;
    readField(c, "width_px", "camera", origin, &w);
    readField(c, "height_px", "camera", origin, &h);
    readField(c, "fov_x_deg", "camera", origin, &fov_deg);
    readField(c, "height_m", "camera", origin, &o->camera.height_m);
    if (!(fov_deg > 0 && fov_deg < 179)) throw ConfigError(origin, "camera.fov_x_deg", "must be in (0, 179)");
    o->camera.intrinsics = Intrinsics::fromFieldOfView(w, h, fov_deg * M_PI / 180.0);
  }
  if (const YAML::Node ob = root["observation"]) {
    checkKeys(ob, {"kind", "placement"}, "observation", origin);
    std::string kind = toString(o->observation), placement = "flat";
    readField(ob, "kind", "observation", origin, &kind);
    readField(ob, "placement", "observation", origin, &placement);
    try {
      o->observation = observationKindFromString(kind);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(origin, "observation.kind", e.what());
    }
    try {
      o->placement = placementSetFromString(placement);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(origin, "observation.placement", e.what());
    }
  }
  if (const YAML::Node r = root["rewards"]) {
    checkKeys(r, {"action", "exploration", "discovery", "reobserve", "terminal", "frontier"},
              "rewards", origin);
    readField(r, "action", "rewards", origin, &o->rewards.action);
    readField(r, "exploration", "rewards", origin, &o->rewards.exploration);
    readField(r, "discovery", "rewards", origin, &o->rewards.discovery);
    readField(r, "reobserve", "rewards", origin, &o->rewards.reobserve);
    readField(r, "terminal", "rewards", origin, &o->rewards.terminal);
    readField(r, "frontier", "rewards", origin, &o->rewards.frontier);
  }
  if (const YAML::Node e = root["error"]) {
    checkKeys(e, {"cell_flip_probability", "num_classes"}, "error", origin);
    readField(e, "cell_flip_probability", "error", origin, &o->error.cell_flip_probability);
    readField(e, "num_classes", "error", origin, &o->error.num_classes);
  }
  if (const YAML::Node p = root["planner"]) {
    checkKeys(p, {"num_simulations", "time_budget_ms", "num_particles", "discount", "max_depth",
                  "exploration_constant", "reuse_tree", "select_by_visits", "reinvigoration_fraction",
                  "reinvigoration_log_ratio", "seed"},
              "planner", origin);
    auto& pl = o->planner;
    readField(p, "num_simulations", "planner", origin, &pl.num_simulations);
    readField(p, "time_budget_ms", "planner", origin, &pl.time_budget_ms);
    readField(p, "num_particles", "planner", origin, &pl.num_particles);
    readField(p, "discount", "planner", origin, &pl.discount);
    readField(p, "max_depth", "planner", origin, &pl.max_depth);
    readField(p, "exploration_constant", "planner", origin, &pl.exploration_constant);
    readField(p, "reuse_tree", "planner", origin, &pl.reuse_tree);
    readField(p, "select_by_visits", "planner", origin, &pl.select_by_visits);
    readField(p, "reinvigoration_fraction", "planner", origin, &pl.reinvigoration_fraction);
    readField(p, "reinvigoration_log_ratio", "planner", origin, &pl.reinvigoration_log_ratio);
    readField(p, "seed", "planner", origin, &pl.seed);
  }
  if (const YAML::Node s = root["search"]) {
    checkKeys(s, {"rollout_policy", "rollout_greedy_probability", "terminal_belief_share",
                  "terminal_confirmations", "max_steps"},
              "search", origin);
    std::string policy = toString(o->rollout_policy);
    readField(s, "rollout_policy", "search", origin, &policy);
    try {
      o->rollout_policy = rolloutPolicyFromString(policy);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(origin, "search.rollout_policy", e.what());
    }
    readField(s, "rollout_greedy_probability", "search", origin, &o->rollout_greedy_probability);
    readField(s, "terminal_belief_share", "search", origin, &o->terminal_belief_share);
    readField(s, "terminal_confirmations", "search", origin, &o->terminal_confirmations);
    readField(s, "max_steps", "search", origin, &o->max_steps);
  }
}

SearchOptions fromNode(const YAML::Node& root, const std::string& origin) {
  SearchOptions o;
  o.camera = referenceCamera(o.grid);
  readOptions(root, origin, &o);
  try {
    o.validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(origin, "options", e.what());
  }
  return o;
}

}  // namespace

SearchOptions loadSearchOptionsFile(const std::string& path) {
  return fromNode(parseYamlFile(path), path);
}

SearchOptions loadSearchOptionsString(const std::string& yaml, const std::string& origin) {
  return fromNode(parseYamlString(yaml, origin), origin);
}

}  // namespace ape
