// The pose estimate as the messages pose_estimation_node publishes and answers with.
//
// Frame: `table` (origin at the outer corner of cell (0, 0), x and y along the grid, z up).
// Units: metres.
#pragma once

#include <vector>

#include <Eigen/Geometry>

#include <std_msgs/Header.h>

#include "active_pose_estimation/GroundTruth.h"
#include "active_pose_estimation/ObjectCells.h"
#include "active_pose_estimation/core/grid.h"
#include "active_pose_estimation/core/scene.h"

namespace ape_nodes {

/// An estimated pose and its voxels in a GroundTruth message (same fields as sim's truth).
active_pose_estimation::GroundTruth toEstimateCells(const ape::PlacedObject& estimate,
                                                    const std::vector<ape::Cell3>& voxels,
                                                    const Eigen::Isometry3d& pose,
                                                    const std_msgs::Header& header);

/// A discrete pose and its voxels as ObjectCells (the action results' estimate).
active_pose_estimation::ObjectCells toObjectCells(const ape::PlacedObject& pose,
                                                  const std::vector<ape::Cell3>& voxels);

}  // namespace ape_nodes
