// The one configuration of the package: every parameter of the search, the pose estimation
// and perception, loaded from one YAML file (config/ape.yaml documents each key and is the
// compiled-in default), checked in one place, and used alike by ape_experiment and the nodes.
//
//   grid, camera, error      shared by both phases, perception and the worlds (SharedOptions)
//   search                   the 2D search: observation, placement, rewards, planner, stop rules
//   pose                     the 3D pose estimation: placement, rewards, planner, stop rules
//   perception               colour classes, cell and voxel decisions, ICP; its cell decisions
//                            (perception.grid, .binary) and the voxels' visibility keys are
//                            shared too: the models predict with them
//
// A file may hold any subset of the keys: a missing key keeps its default, an unknown key or
// a bad value throws ConfigError "<file>: <section.key>: <problem>". Overrides (the tool's
// command line, a node's parameters) go through ConfigOverrides, which says what it changed.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "active_pose_estimation/perception/perception.h"
#include "active_pose_estimation/pose/pose_model.h"
#include "active_pose_estimation/search/search_options.h"

namespace ape {

struct Configuration {
  // One copy of what the phases share; the models, perception and the worlds take it by
  // reference (core/shared_options.h).
  SharedOptions shared;
  SearchOptions search;
  PoseOptions pose;
  perception::PerceptionOptions perception;

  // The compiled-in defaults (equal to config/ape.yaml; a test checks it).
  Configuration();

  // Each part. Throws std::invalid_argument naming the field.
  void validate() const;
};

// Throws ConfigError naming the file and field (also for a value validate() refuses), and
// for a file that is empty or holds no map.
Configuration loadConfigurationFile(const std::string& path);
Configuration loadConfigurationString(const std::string& yaml,
                                      const std::string& origin = "<string>");

// Explicit overrides of a loaded configuration, as a command line or node parameters give
// them. Each field that is set replaces the configuration's value.
struct ConfigOverrides {
  std::optional<int> num_simulations;    // both phases' planners
  std::optional<int> num_particles;      // both phases' planners
  std::optional<double> time_budget_ms;  // both phases' planners
  std::optional<int> search_max_steps;
  std::optional<int> pose_max_steps;
  std::optional<std::string> observation;       // grid | binary
  std::optional<std::string> policy;            // pomcp | sweep | greedy (the search's)
  std::optional<std::string> search_placement;  // flat | upright | any
  std::optional<std::string> pose_placement;    // flat | upright | any

  // Applies the set fields and validates. Throws std::invalid_argument naming the override
  // and the problem: `prefix` before its name, "~" for node parameters ("~n_sim"), or "--"
  // for command-line options, which spell '_' as '-' ("--n-sim").
  void applyTo(Configuration* config, const std::string& prefix = "") const;
  // "n_sim=50 particles=100" for a start-up log line; empty when nothing is overridden.
  std::string describe() const;
};

}  // namespace ape
