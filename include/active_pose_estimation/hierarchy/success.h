// The one definition of an episode's success, which ape_experiment's rows and summary, the
// ROS tests and find_object_client all use, and the check of an estimate against a truth it
// rests on.
//
// A phase ends by its stop rules when its terminal rule or its settle rule ended it
// (pomcp::concluded): both answer with a belief that has concentrated. The budget does not.
//
//   search      the search ended by its stop rules with the believed footprint equal to the
//               true footprint (the paper's measure of the search); for a target off the
//               grid, whose cells no hypothesis need match, with the truth in the basin of
//               the top hypothesis: the centroids of their cubes at most one cell apart and
//               the rotation between them at most 50 deg (the nearest hypothesis lies within
//               0.71 cell and 45 deg), the placement (flat, upright) right;
//   pose        the pose phase ended by its stop rules with the estimated voxels equal to
//               the true voxels (the paper's measure of the pose estimation); off the grid,
//               with the final estimate's pose within the rule's off-grid tolerances;
//   end to end  both phases ended by their stop rules, and the final estimate is right:
//               its voxels are the true voxels and its pose (refined, where points were seen)
//               lies within the rule's tolerances of the truth (off the grid: its pose within
//               the off-grid tolerances, whatever its voxels). A phase that spent its budget
//               may still hand on the right estimate; that is not the hierarchy working.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "active_pose_estimation/core/object_library.h"
#include "active_pose_estimation/core/scene.h"
#include "active_pose_estimation/pose/pose_episode.h"
#include "active_pose_estimation/search/search_episode.h"

namespace ape {

// How far a right estimate's pose may lie from the truth (ape::poseError: minimised
// over the frames of the true voxels, so symmetric letters are judged fairly).
struct SuccessRule {
  double max_translation_m = 0.005;
  double max_rotation_rad = 0.05;
  // Off the grid (a target between the hypotheses) the rotation may be off by this much: the
  // rule of a pose estimator, 5 mm and 5 deg.
  double off_grid_max_rotation_rad = 5.0 * M_PI / 180.0;
  void validate() const;  // throws std::invalid_argument naming the field
};

// An estimate against the truth.
struct EstimateCheck {
  bool cells_equal = false;    // the estimated voxels equal the true voxels (as sets)
  bool off_grid = false;       // the truth lies off the grid: only the pose's error counts
  double translation_m = 0.0;  // the estimated pose's error (ape::poseError)
  double rotation_rad = 0.0;
  std::string text;  // "estimate: ... | truth: ... | cells ..., error ..." (a log line)
  // The voxels are right and the pose within the rule's tolerances (off the grid: the pose
  // within the rule's off-grid tolerances).
  bool within(const SuccessRule& rule) const;
};

// The estimate (a discrete pose, its voxels in any order, the pose it ended at) against the
// true placement. Throws std::invalid_argument for an object that is not in `lib`.
EstimateCheck checkEstimate(const PlacedObject& estimate, std::vector<Cell3> estimated_voxels,
                            const Eigen::Isometry3d& estimated_pose, const PlacedObject& truth,
                            const ObjectLibrary& lib, double cell_size_m);

bool searchSucceeded(const SearchResult& search);
// On the grid only: off it, whether the pose phase succeeded needs the estimate's check
// (judgeEpisode).
bool poseSucceeded(const PoseResult& pose);
// Off the grid: the top hypothesis's basin that the search's judgement asks the truth to lie in.
constexpr double kOffGridSearchMaxCells = 1.0;
constexpr double kOffGridSearchMaxRotationRad = 50.0 * M_PI / 180.0;
// The end-to-end rule from what any caller knows: how each phase ended and the final
// estimate's check.
bool endToEndSucceeded(bool search_concluded, bool pose_concluded, const EstimateCheck& check,
                       const SuccessRule& rule);

struct EpisodeSuccess {
  bool search = false;
  bool pose = false;
  bool end_to_end = false;
  // The episode's answer lies on an object of the target's colour and another shape: the
  // last phase that ran concluded with an estimate that covers a cell of one (a scene's
  // targetColoured() distractor).
  bool on_distractor = false;
};
// `pose` and `check` are null when the pose phase did not run.
EpisodeSuccess judgeEpisode(const SearchResult& search, const PoseResult* pose,
                            const EstimateCheck* check, const SuccessRule& rule);
// EpisodeSuccess::on_distractor for a scene.
bool endedOnDistractor(const SearchResult& search, const PoseResult* pose, const Scene& scene,
                       const ObjectLibrary& lib);

}  // namespace ape
