// The hierarchy's final estimate (Hellwig et al. §IV-B, after the pose phase): the pose
// belief's top hypothesis, refined by ICP against the target's points of every view the pose
// phase used, with its covariance and confidence. The one definition that ape_experiment and
// pose_estimation_node report.
//
// Frames: table (origin at the outer corner of cell (0, 0), z up); the pose is the object frame
// of perception::objectPose. Units: metres, radians.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "active_pose_estimation/core/object_library.h"
#include "active_pose_estimation/core/scene.h"
#include "active_pose_estimation/perception/perception.h"
#include "active_pose_estimation/pose/pose_episode.h"

namespace ape {

struct PoseEstimate {
  PlacedObject discrete;      // the voxel set holding the most belief, one of its poses
  std::vector<Cell3> voxels;  // its voxels, sorted
  // refined.pose: the estimate (the discrete pose when ICP had no points, failed or was
  // discarded by perception.icp's correction gates); refined.fit: how the points fit it.
  perception::RefinedPose refined;
  // Row-major 6 x 6 over (x, y, z, rotation about x, y, z): the belief's second moment about
  // the estimate (each particle's object frame against the estimate's: translation and
  // rotation vector), plus the fit's rms squared on the translation diagonal and the rms
  // squared over the cell size squared on the rotation diagonal. A spread to gate on, not a
  // calibrated posterior.
  std::array<double, 36> covariance{};
  double top_share = 0.0;  // the belief's share of the estimated voxel set
  // top_share times the share of the observed target points within
  // perception.icp.inlier_distance_m of the model at the estimate; in [0, 1]; 0 when no
  // target point was seen.
  double confidence = 0.0;
  std::string refinement_error;  // ICP threw: why (the discrete pose is kept)

  // The square root of the translational block's trace, metres.
  double positionSpreadM() const;
};

// The final estimate of a pose episode from the target's points (table frame) its views
// saw; nullopt when the belief holds no hypothesis yet (before the first view). With
// ErrorModel::same_colour_distractors only the points within half a cell of the discrete
// estimate's cubes are refined on (another object of the target's colour stands a free cell
// apart).
std::optional<PoseEstimate> finalEstimate(const PoseEpisode& pose, const ObjectLibrary& lib,
                                          double cell_size_m,
                                          const std::vector<Eigen::Vector3d>& target_points,
                                          const perception::IcpOptions& icp);

}  // namespace ape
