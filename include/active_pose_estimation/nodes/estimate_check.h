// Evaluation of a pose estimate against the simulator's ground truth (tests, the demo and
// find_object_client only: the estimators never read sim/ground_truth): the messages as the
// hierarchy's check and success rule take them (hierarchy/success.h). Frames: both in
// `table`; metres, rad.
#pragma once

#include <geometry_msgs/PoseStamped.h>

#include "active_pose_estimation/FindObjectAction.h"
#include "active_pose_estimation/GroundTruth.h"
#include "active_pose_estimation/ObjectCells.h"
#include "active_pose_estimation/core/object_library.h"
#include "active_pose_estimation/hierarchy/success.h"

namespace ape_nodes {

/// Compares pose/estimate_cells + pose/estimate with sim/ground_truth (its object, anchor
/// and orientation). Throws std::invalid_argument when the truth's object is not in `library`,
/// or a message's voxel arrays differ in length.
ape::EstimateCheck checkEstimate(const active_pose_estimation::GroundTruth& estimate_cells,
                                 const geometry_msgs::PoseStamped& estimate,
                                 const active_pose_estimation::GroundTruth& truth,
                                 const ape::ObjectLibrary& library, double cell_size_m);
/// The same for an action's result (ObjectCells and the refined pose).
ape::EstimateCheck checkEstimate(const active_pose_estimation::ObjectCells& estimate_cells,
                                 const geometry_msgs::PoseStamped& estimate,
                                 const active_pose_estimation::GroundTruth& truth,
                                 const ape::ObjectLibrary& library, double cell_size_m);

/// The end-to-end success (ape::endToEndSucceeded) of a find_object result whose estimate
/// was checked against the truth: both phases stopped "terminal" and the check is within
/// `rule`.
bool endToEndSucceeded(const active_pose_estimation::FindObjectResult& result,
                       const ape::EstimateCheck& check, const ape::SuccessRule& rule);

}  // namespace ape_nodes
