// What both phases, their models, perception and the worlds share, in one place: the table's
// grid, the camera, the error model of observations, how a grid observation decides a cell and
// when a voxel counts as seen. The configuration holds the one instance
// (Configuration::shared; its keys are config/ape.yaml's `grid`, `camera`, `error`,
// `perception.grid`, `perception.binary` and the visibility keys of `perception.voxels`), and
// the models, perception and the worlds take it by reference: what the search predicts, the
// pose model predicts and perception decides is the same by construction.
#pragma once

#include "active_pose_estimation/core/camera.h"
#include "active_pose_estimation/core/grid.h"
#include "active_pose_estimation/core/observation.h"
#include "active_pose_estimation/core/view_raster.h"

namespace ape {

struct SharedOptions {
  GridSpec grid;
  CameraSpec camera;
  ErrorModel error;
  GridDecisionRules grid_rules;  // perception.grid, perception.binary
  VisibilityOptions visibility;  // the visibility keys of perception.voxels

  // Throws std::invalid_argument naming the field as the configuration file spells it
  // ("grid.width", "camera.height_m", "perception.grid.min_cell_share", ...).
  void validate() const;
};

}  // namespace ape
