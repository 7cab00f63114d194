// Turns a core Scene into the simulator's world of axis-aligned boxes.
//
// Frame: `table` (origin at the outer corner of grid cell (0, 0), x and y along the grid, z up,
// table top at z = 0). Units: metres; colours linear RGB in [0, 1].
//
// Every voxel of the target becomes a cube labelled kLabelTarget (red by default), every voxel
// of the i-th distractor a cube labelled kLabelDistractor in colour distractors[i % size]
// (never red), and every obstacle cell one box, one cell wide and grid.levels cells high,
// labelled kLabelObstacle (grey). The table top covers the grid plus `table_margin_m` on
// each side.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "active_pose_estimation/core/object_library.h"
#include "active_pose_estimation/core/scene.h"
#include "active_pose_estimation/sim/world.h"

namespace ape::sim {

struct SceneColours {
  Eigen::Vector3f target{0.85f, 0.10f, 0.10f};  ///< red (doc/design.md section 2)
  /// Cycled over the distractors: blue, green, yellow, purple.
  std::vector<Eigen::Vector3f> distractors{{0.10f, 0.25f, 0.85f},
                                           {0.10f, 0.70f, 0.20f},
                                           {0.90f, 0.80f, 0.10f},
                                           {0.55f, 0.20f, 0.75f}};
  Eigen::Vector3f obstacle{0.35f, 0.35f, 0.35f};  ///< dark grey
  Eigen::Vector3f table{0.80f, 0.80f, 0.80f};     ///< light grey
  double table_margin_m = 0.20;  ///< table top beyond the grid on each side
};

/// The boxes of `scene` (which should be valid: Scene::validate). Throws
/// std::invalid_argument for an unknown object name or an empty distractor colour list.
WorldDescription worldFromScene(const ape::Scene& scene, const ape::ObjectLibrary& library,
                                const SceneColours& colours = SceneColours());

}  // namespace ape::sim
