// Evaluation of a pose estimate against the simulator's ground truth (tests and the demo
// only: the estimators never read sim/ground_truth). Frames: both in `table`; metres, rad.
#pragma once

#include <string>

#include <geometry_msgs/PoseStamped.h>

#include "active_pose_estimation/GroundTruth.h"
#include "active_pose_estimation/ObjectCells.h"
#include "active_pose_estimation/core/object_library.h"

namespace ape_nodes {

struct EstimateCheck {
  bool cells_equal = false;    ///< the estimated voxels equal the true voxels (as sets)
  double translation_m = 0.0;  ///< perception::poseError: minimised over equivalent frames
  double rotation_rad = 0.0;
  std::string text;            ///< "estimate ... | truth ... | error ..." for a log line
};

/// Compares pose/estimate_cells + pose/estimate with sim/ground_truth. Throws
/// std::invalid_argument when the truth's object is not in `library`, or a message's voxel
/// arrays differ in length.
EstimateCheck checkEstimate(const active_pose_estimation::GroundTruth& estimate_cells,
                            const geometry_msgs::PoseStamped& estimate,
                            const active_pose_estimation::GroundTruth& truth,
                            const ape::ObjectLibrary& library, double cell_size_m);
/// The same for an action's result (ObjectCells and the refined pose).
EstimateCheck checkEstimate(const active_pose_estimation::ObjectCells& estimate_cells,
                            const geometry_msgs::PoseStamped& estimate,
                            const active_pose_estimation::GroundTruth& truth,
                            const ape::ObjectLibrary& library, double cell_size_m);

}  // namespace ape_nodes
