// Turns a core Scene into the simulator's world of axis-aligned boxes.
//
// Frame: `table` (origin at the outer corner of grid cell (0, 0), x and y along the grid, z up,
// table top at z = 0). Units: metres; colours linear RGB in [0, 1].
//
// Every voxel of the target becomes a cube labelled kLabelTarget (red by default), every voxel
// of the i-th distractor a cube labelled kLabelDistractor in the colour it names (the target's,
// or distractors[k] for the k-th of ape::distractorColourNames()) or else distractors[i % size]
// (never red), and every obstacle cell one box, one cell wide and grid.levels cells high,
// labelled kLabelObstacle (grey). The table top covers the grid plus `table_margin_m` on
// each side.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "active_pose_estimation/core/object_library.h"
#include "active_pose_estimation/core/scene.h"
#include "active_pose_estimation/sim/simulator.h"
#include "active_pose_estimation/sim/world.h"

namespace ape::sim {

struct SceneColours {
  Eigen::Vector3f target{0.85f, 0.10f, 0.10f};  ///< red (doc/design.md section 2)
  /// The distractors' colours, in the order of ape::distractorColourNames(): blue, green,
  /// yellow, purple.
  std::vector<Eigen::Vector3f> distractors{
      {0.10f, 0.25f, 0.85f}, {0.10f, 0.70f, 0.20f}, {0.90f, 0.80f, 0.10f}, {0.55f, 0.20f, 0.75f}};
  Eigen::Vector3f obstacle{0.35f, 0.35f, 0.35f};  ///< dark grey
  Eigen::Vector3f table{0.80f, 0.80f, 0.80f};     ///< light grey
  double table_margin_m = 0.20;                   ///< table top beyond the grid on each side
};

/// The boxes of `scene` (which should be valid: Scene::validate). Throws
/// std::invalid_argument for an unknown object name or an empty distractor colour list.
WorldDescription worldFromScene(const ape::Scene& scene, const ape::ObjectLibrary& library,
                                const SceneColours& colours = SceneColours());

/// The one way a simulator comes to a scene, for ape_experiment and sim_node alike: a new
/// simulator (`options` give the camera, its noise and the arm; the scene its grid and start
/// cell), then startScene(). Throws as the Simulator's constructor and startScene().
std::unique_ptr<Simulator> makeSceneSimulator(const std::string& urdf_path, SimOptions options,
                                              const ape::Scene& scene,
                                              const ape::ObjectLibrary& library,
                                              uint64_t noise_seed,
                                              const SceneColours& colours = SceneColours());
/// Starts an episode of `scene` in `sim` (Simulator::reset): its grid, its boxes, its start
/// cell, the camera's noise reseeded by `noise_seed`. The state equals a new simulator's for
/// the scene, so an episode never depends on the ones before it. Throws std::invalid_argument
/// for an unknown object or an invalid grid or start, std::runtime_error for a start out of
/// reach; on a throw `sim` is unchanged.
void startScene(Simulator* sim, const ape::Scene& scene, const ape::ObjectLibrary& library,
                uint64_t noise_seed, const SceneColours& colours = SceneColours());

}  // namespace ape::sim
