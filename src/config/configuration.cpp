#include "active_pose_estimation/config/configuration.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "active_pose_estimation/core/yaml_util.h"

namespace ape {

Configuration::Configuration() {
  // config/ape.yaml's camera: 64 x 64 px, 28.0725 deg, 0.20 m (referenceCamera() to 1e-5 px).
  shared.camera.intrinsics = Intrinsics::fromFieldOfView(64, 64, 28.0725 * M_PI / 180.0);
  shared.camera.height_m = 0.20;
}

void Configuration::validate() const {
  shared.validate();
  search.validate(shared);
  pose.validate();
  try {
    perception.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("perception.") + e.what());
  }
}

// ---------------------------------------------------------------------------- loading

namespace {

// Reads a string field through `parse` (which throws std::invalid_argument on a bad value).
template <class T, class Parse>
void readEnum(const YAML::Node& node, const std::string& key, const std::string& path,
              const std::string& origin, Parse parse, T* out) {
  if (!node[key]) return;
  std::string text;
  readField(node, key, path, origin, &text);
  try {
    *out = parse(text);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(origin, path + "." + key, e.what());
  }
}

void readGrid(const YAML::Node& g, const std::string& origin, GridSpec* grid) {
  checkKeys(g, {"width", "height", "levels", "cell_size_m"}, "grid", origin);
  readField(g, "width", "grid", origin, &grid->width);
  readField(g, "height", "grid", origin, &grid->height);
  readField(g, "levels", "grid", origin, &grid->levels);
  readField(g, "cell_size_m", "grid", origin, &grid->cell_size_m);
}

void readCamera(const YAML::Node& c, const std::string& origin, CameraSpec* camera) {
  checkKeys(c, {"width_px", "height_px", "fov_x_deg", "height_m", "tilt_deg", "yaw_deg"}, "camera",
            origin);
  int w = camera->intrinsics.width, h = camera->intrinsics.height;
  double fov_deg = 2.0 * std::atan(0.5 * w / camera->intrinsics.fx) * 180.0 / M_PI;
  readField(c, "width_px", "camera", origin, &w);
  readField(c, "height_px", "camera", origin, &h);
  readField(c, "fov_x_deg", "camera", origin, &fov_deg);
  readField(c, "height_m", "camera", origin, &camera->height_m);
  readField(c, "tilt_deg", "camera", origin, &camera->tilt_deg);
  readField(c, "yaw_deg", "camera", origin, &camera->yaw_deg);
  if (!(fov_deg > 0 && fov_deg < 179))
    throw ConfigError(origin, "camera.fov_x_deg", "must be in (0, 179)");
  camera->intrinsics = Intrinsics::fromFieldOfView(w, h, fov_deg * M_PI / 180.0);
}

void readError(const YAML::Node& e, const std::string& origin, ErrorModel* error) {
  checkKeys(e, {"cell_flip_probability", "num_classes", "same_colour_distractors"}, "error",
            origin);
  readField(e, "same_colour_distractors", "error", origin, &error->same_colour_distractors);
  readField(e, "cell_flip_probability", "error", origin, &error->cell_flip_probability);
  readField(e, "num_classes", "error", origin, &error->num_classes);
}

void readPlanner(const YAML::Node& p, const std::string& path, const std::string& origin,
                 pomcp::PlannerOptions* pl) {
  checkKeys(p,
            {"num_simulations", "time_budget_ms", "num_particles", "discount", "max_depth",
             "exploration_constant", "reuse_tree", "select_by_visits", "reinvigoration_fraction",
             "reinvigoration_log_ratio", "seed"},
            path, origin);
  readField(p, "num_simulations", path, origin, &pl->num_simulations);
  readField(p, "time_budget_ms", path, origin, &pl->time_budget_ms);
  readField(p, "num_particles", path, origin, &pl->num_particles);
  readField(p, "discount", path, origin, &pl->discount);
  readField(p, "max_depth", path, origin, &pl->max_depth);
  readField(p, "exploration_constant", path, origin, &pl->exploration_constant);
  readField(p, "reuse_tree", path, origin, &pl->reuse_tree);
  readField(p, "select_by_visits", path, origin, &pl->select_by_visits);
  readField(p, "reinvigoration_fraction", path, origin, &pl->reinvigoration_fraction);
  readField(p, "reinvigoration_log_ratio", path, origin, &pl->reinvigoration_log_ratio);
  readField(p, "seed", path, origin, &pl->seed);
}

// The keys both phases have (PhaseOptions), under `path` ("search" or "pose").
void readPhase(const YAML::Node& s, const std::string& path, const std::string& origin,
               PhaseOptions* o) {
  if (const YAML::Node p = s["planner"]) readPlanner(p, path + ".planner", origin, &o->planner);
  readEnum(s, "rollout_policy", path, origin, rolloutPolicyFromString, &o->rollout_policy);
  readField(s, "rollout_greedy_probability", path, origin, &o->rollout_greedy_probability);
  readField(s, "terminal_belief_share", path, origin, &o->terminal_belief_share);
  readField(s, "terminal_confirmations", path, origin, &o->terminal_confirmations);
  readField(s, "settle_views", path, origin, &o->settle_views);
  readField(s, "max_steps", path, origin, &o->max_steps);
}
const std::set<std::string> kPhaseKeys = {"planner",
                                          "rollout_policy",
                                          "rollout_greedy_probability",
                                          "terminal_belief_share",
                                          "terminal_confirmations",
                                          "settle_views",
                                          "max_steps"};
std::set<std::string> withPhaseKeys(std::set<std::string> own) {
  own.insert(kPhaseKeys.begin(), kPhaseKeys.end());
  return own;
}

void readSearch(const YAML::Node& s, const std::string& origin, SearchOptions* o) {
  checkKeys(s, withPhaseKeys({"observation", "policy", "placement", "rewards", "share_margin"}),
            "search", origin);
  readField(s, "share_margin", "search", origin, &o->share_margin);
  readEnum(s, "observation", "search", origin, observationKindFromString, &o->observation);
  readEnum(s, "policy", "search", origin, searchPolicyFromString, &o->policy);
  readEnum(s, "placement", "search", origin, placementSetFromString, &o->placement);
  if (const YAML::Node r = s["rewards"]) {
    const std::string path = "search.rewards";
    checkKeys(r, {"action", "exploration", "discovery", "reobserve", "terminal", "frontier"}, path,
              origin);
    readField(r, "action", path, origin, &o->rewards.action);
    readField(r, "exploration", path, origin, &o->rewards.exploration);
    readField(r, "discovery", path, origin, &o->rewards.discovery);
    readField(r, "reobserve", path, origin, &o->rewards.reobserve);
    readField(r, "terminal", path, origin, &o->rewards.terminal);
    readField(r, "frontier", path, origin, &o->rewards.frontier);
  }
  readPhase(s, "search", origin, o);
}

void readPose(const YAML::Node& s, const std::string& origin, PoseOptions* o) {
  checkKeys(s, withPhaseKeys({"placement", "rewards"}), "pose", origin);
  readEnum(s, "placement", "pose", origin, placementSetFromString, &o->placement);
  if (const YAML::Node r = s["rewards"]) {
    const std::string path = "pose.rewards";
    checkKeys(r, {"action", "reobserve", "terminal", "refinement"}, path, origin);
    readField(r, "action", path, origin, &o->rewards.action);
    readField(r, "reobserve", path, origin, &o->rewards.reobserve);
    readField(r, "terminal", path, origin, &o->rewards.terminal);
    readField(r, "refinement", path, origin, &o->rewards.refinement);
  }
  readPhase(s, "pose", origin, o);
}

// perception's keys: its own into *o, the cell decisions and the voxels' visibility into *shared.
void readPerception(const YAML::Node& root, const std::string& origin,
                    perception::PerceptionOptions* o, SharedOptions* shared) {
  checkKeys(root, {"colours", "grid", "binary", "voxels", "icp"}, "perception", origin);
  if (const YAML::Node n = root["colours"]) {
    const std::string path = "perception.colours";
    checkKeys(n,
              {"target_hue_deg", "target_hue_tolerance_deg", "min_saturation",
               "max_table_value_drop", "normalise_illumination", "min_reference_value"},
              path, origin);
    readField(n, "target_hue_deg", path, origin, &o->colours.target_hue_deg);
    readField(n, "target_hue_tolerance_deg", path, origin, &o->colours.target_hue_tolerance_deg);
    readField(n, "min_saturation", path, origin, &o->colours.min_saturation);
    readField(n, "max_table_value_drop", path, origin, &o->colours.max_table_value_drop);
    readField(n, "normalise_illumination", path, origin, &o->colours.normalise_illumination);
    readField(n, "min_reference_value", path, origin, &o->colours.min_reference_value);
  }
  if (const YAML::Node n = root["grid"]) {
    const std::string path = "perception.grid";
    checkKeys(n, {"min_cell_share", "min_pixels_per_cell"}, path, origin);
    readField(n, "min_cell_share", path, origin, &shared->grid_rules.min_cell_share);
    readField(n, "min_pixels_per_cell", path, origin, &shared->grid_rules.min_pixels_per_cell);
  }
  if (const YAML::Node n = root["binary"]) {
    const std::string path = "perception.binary";
    checkKeys(n, {"min_target_pixels"}, path, origin);
    readField(n, "min_target_pixels", path, origin, &shared->grid_rules.min_target_pixels);
  }
  if (const YAML::Node n = root["voxels"]) {
    const std::string path = "perception.voxels";
    checkKeys(
        n,
        {"min_points_per_quadrant", "min_points_per_voxel", "edge_margin_m", "min_face_area_px",
         "min_face_width_px", "min_border_px", "min_depth_m", "max_depth_m", "stereo_baseline_m"},
        path, origin);
    readField(n, "edge_margin_m", path, origin, &o->edge_margin_m);
    readField(n, "min_points_per_quadrant", path, origin, &o->min_points_per_quadrant);
    readField(n, "min_points_per_voxel", path, origin, &o->min_points_per_voxel);
    readField(n, "min_face_area_px", path, origin, &shared->visibility.min_face_area_px);
    readField(n, "min_face_width_px", path, origin, &shared->visibility.min_face_width_px);
    readField(n, "min_border_px", path, origin, &shared->visibility.min_border_px);
    readField(n, "min_depth_m", path, origin, &shared->visibility.min_depth_m);
    readField(n, "max_depth_m", path, origin, &shared->visibility.max_depth_m);
    readField(n, "stereo_baseline_m", path, origin, &shared->visibility.stereo_baseline_m);
  }
  if (const YAML::Node n = root["icp"]) {
    const std::string path = "perception.icp";
    checkKeys(n,
              {"max_iterations", "max_correspondence_m", "downsample_leaf_m",
               "model_samples_per_edge", "max_correction_m", "max_correction_deg",
               "inlier_distance_m", "flying_pixel_max_incidence_deg", "min_point_height_m",
               "planar", "basin_deg", "basin_m", "start_step_deg"},
              path, origin);
    readField(n, "max_iterations", path, origin, &o->icp.max_iterations);
    readField(n, "max_correspondence_m", path, origin, &o->icp.max_correspondence_m);
    readField(n, "downsample_leaf_m", path, origin, &o->icp.downsample_leaf_m);
    readField(n, "model_samples_per_edge", path, origin, &o->icp.model_samples_per_edge);
    readField(n, "max_correction_m", path, origin, &o->icp.max_correction_m);
    readField(n, "max_correction_deg", path, origin, &o->icp.max_correction_deg);
    readField(n, "inlier_distance_m", path, origin, &o->icp.inlier_distance_m);
    readField(n, "planar", path, origin, &o->icp.planar);
    readField(n, "basin_deg", path, origin, &o->icp.basin_deg);
    readField(n, "basin_m", path, origin, &o->icp.basin_m);
    readField(n, "start_step_deg", path, origin, &o->icp.start_step_deg);
    readField(n, "flying_pixel_max_incidence_deg", path, origin,
              &o->flying_pixel_max_incidence_deg);
    readField(n, "min_point_height_m", path, origin, &o->min_point_height_m);
  }
}

// The field a validate() message names ("grid.width: must be >= 1" -> "grid.width").
ConfigError asConfigError(const std::string& origin, const std::string& what) {
  const size_t colon = what.find(": ");
  if (colon == std::string::npos) return ConfigError(origin, "options", what);
  return ConfigError(origin, what.substr(0, colon), what.substr(colon + 2));
}

Configuration fromNode(const YAML::Node& root, const std::string& origin) {
  checkKeys(root, {"grid", "camera", "error", "search", "pose", "perception"}, "", origin);
  Configuration c;
  if (const YAML::Node g = root["grid"]) {
    readGrid(g, origin, &c.shared.grid);
    c.shared.camera = referenceCamera(c.shared.grid);  // the reference footprint unless given
  }
  if (const YAML::Node n = root["camera"]) readCamera(n, origin, &c.shared.camera);
  if (const YAML::Node n = root["error"]) readError(n, origin, &c.shared.error);
  if (const YAML::Node n = root["search"]) readSearch(n, origin, &c.search);
  if (const YAML::Node n = root["pose"]) readPose(n, origin, &c.pose);
  if (const YAML::Node n = root["perception"]) readPerception(n, origin, &c.perception, &c.shared);
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    throw asConfigError(origin, e.what());
  }
  return c;
}

}  // namespace

Configuration loadConfigurationFile(const std::string& path) {
  return fromNode(parseYamlFile(path), path);
}

Configuration loadConfigurationString(const std::string& yaml, const std::string& origin) {
  return fromNode(parseYamlString(yaml, origin), origin);
}

// ---------------------------------------------------------------------------- overrides

void ConfigOverrides::applyTo(Configuration* c, const std::string& prefix) const {
  auto fail = [&](std::string name, const std::string& why) {
    if (prefix == "--") std::replace(name.begin(), name.end(), '_', '-');  // "--n-sim"
    throw std::invalid_argument(prefix + name + ": " + why);
  };
  if (num_simulations) {
    if (*num_simulations < 1) fail("n_sim", "must be >= 1");
    c->search.planner.num_simulations = c->pose.planner.num_simulations = *num_simulations;
  }
  if (num_particles) {
    if (*num_particles < 1) fail("particles", "must be >= 1");
    c->search.planner.num_particles = c->pose.planner.num_particles = *num_particles;
  }
  if (time_budget_ms) {
    if (!(*time_budget_ms > 0.0) || !std::isfinite(*time_budget_ms))
      fail("time_budget_ms", "must be a finite number > 0");
    c->search.planner.time_budget_ms = c->pose.planner.time_budget_ms = *time_budget_ms;
  }
  if (search_max_steps) {
    if (*search_max_steps < 1) fail("max_steps", "must be >= 1");
    c->search.max_steps = *search_max_steps;
  }
  if (pose_max_steps) {
    if (*pose_max_steps < 1) fail("pose_max_steps", "must be >= 1");
    c->pose.max_steps = *pose_max_steps;
  }
  try {
    if (observation) c->search.observation = observationKindFromString(*observation);
  } catch (const std::invalid_argument& e) {
    fail("observation", e.what());
  }
  try {
    if (policy) c->search.policy = searchPolicyFromString(*policy);
  } catch (const std::invalid_argument& e) {
    fail("policy", e.what());
  }
  try {
    if (search_placement) c->search.placement = placementSetFromString(*search_placement);
  } catch (const std::invalid_argument& e) {
    fail("placement", e.what());
  }
  try {
    if (pose_placement) c->pose.placement = placementSetFromString(*pose_placement);
  } catch (const std::invalid_argument& e) {
    fail("pose_placement", e.what());
  }
  c->validate();
}

std::string ConfigOverrides::describe() const {
  std::ostringstream s;
  auto put = [&](const char* name, const auto& v) {
    if (v) s << (s.tellp() > 0 ? " " : "") << name << "=" << *v;
  };
  put("n_sim", num_simulations);
  put("particles", num_particles);
  put("time_budget_ms", time_budget_ms);
  put("max_steps", search_max_steps);
  put("pose_max_steps", pose_max_steps);
  put("observation", observation);
  put("policy", policy);
  put("placement", search_placement);
  put("pose_placement", pose_placement);
  return s.str();
}

}  // namespace ape
