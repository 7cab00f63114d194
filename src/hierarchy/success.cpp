#include "active_pose_estimation/hierarchy/success.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "active_pose_estimation/perception/perception.h"

namespace ape {

void SuccessRule::validate() const {
  if (!(max_translation_m >= 0.0) || !std::isfinite(max_translation_m))
    throw std::invalid_argument("max_translation_m: must be a finite number >= 0");
  if (!(max_rotation_rad >= 0.0) || !std::isfinite(max_rotation_rad))
    throw std::invalid_argument("max_rotation_rad: must be a finite number >= 0");
  if (!(off_grid_max_rotation_rad >= 0.0) || !std::isfinite(off_grid_max_rotation_rad))
    throw std::invalid_argument("off_grid_max_rotation_rad: must be a finite number >= 0");
}

bool EstimateCheck::within(const SuccessRule& rule) const {
  if (off_grid)
    return translation_m <= rule.max_translation_m &&
           rotation_rad <= rule.off_grid_max_rotation_rad;
  return cells_equal && translation_m <= rule.max_translation_m &&
         rotation_rad <= rule.max_rotation_rad;
}

namespace {

std::string describe(const PlacedObject& p, const Eigen::Isometry3d& pose, size_t voxels) {
  char buf[256];
  const Eigen::Vector3d t = pose.translation();
  std::snprintf(
      buf, sizeof(buf), "%s anchor (%d, %d) orientation %d at (%.4f, %.4f, %.4f) m, %zu voxels",
      p.object.c_str(), p.anchor.x, p.anchor.y, p.orientation, t.x(), t.y(), t.z(), voxels);
  return buf;
}

}  // namespace

EstimateCheck checkEstimate(const PlacedObject& estimate, std::vector<Cell3> estimated_voxels,
                            const Eigen::Isometry3d& estimated_pose, const PlacedObject& truth,
                            const ObjectLibrary& lib, double cell_size_m) {
  lib.get(truth.object);  // throws for an unknown object
  std::vector<Cell3> true_voxels = truth.voxels(lib);
  std::sort(true_voxels.begin(), true_voxels.end());
  std::sort(estimated_voxels.begin(), estimated_voxels.end());
  EstimateCheck c;
  c.cells_equal = estimated_voxels == true_voxels;
  c.off_grid = truth.off_grid.has_value();
  const PoseError err = poseError(estimated_pose, truth, lib, cell_size_m);
  c.translation_m = err.translation_m;
  c.rotation_rad = err.rotation_rad;
  std::ostringstream s;
  s << "estimate: " << describe(estimate, estimated_pose, estimated_voxels.size()) << " | truth: "
    << describe(truth, perception::objectPose(truth, lib, cell_size_m), true_voxels.size())
    << " | cells " << (c.cells_equal ? "equal" : "DIFFER") << ", error " << c.translation_m * 1e3
    << " mm, " << c.rotation_rad << " rad";
  c.text = s.str();
  return c;
}

bool searchSucceeded(const SearchResult& search) {
  if (!search.concluded()) return false;
  if (search.truth_off_grid)
    return search.top_error.translation_m <= kOffGridSearchMaxCells * search.cell_size_m + 1e-12 &&
           search.top_error.rotation_rad <= kOffGridSearchMaxRotationRad;
  return search.estimate == search.truth;
}

bool poseSucceeded(const PoseResult& pose) {
  return pose.concluded() && pose.estimated_voxels == pose.true_voxels;
}

bool endToEndSucceeded(bool search_concluded, bool pose_concluded, const EstimateCheck& check,
                       const SuccessRule& rule) {
  return search_concluded && pose_concluded && check.within(rule);
}

EpisodeSuccess judgeEpisode(const SearchResult& search, const PoseResult* pose,
                            const EstimateCheck* check, const SuccessRule& rule) {
  EpisodeSuccess s;
  s.search = searchSucceeded(search);
  if (pose)
    s.pose = pose->truth_off_grid ? pose->concluded() && check && check->within(rule)
                                  : poseSucceeded(*pose);
  if (pose && check)
    s.end_to_end = endToEndSucceeded(search.concluded(), pose->concluded(), *check, rule);
  return s;
}

bool endedOnDistractor(const SearchResult& search, const PoseResult* pose, const Scene& scene,
                       const ObjectLibrary& lib) {
  std::vector<Cell2> answer;
  if (pose) {
    if (!pose->concluded()) return false;
    for (const Cell3& v : pose->estimated_voxels) answer.push_back(Cell2{v.x, v.y});
  } else {
    if (!search.concluded()) return false;
    answer = search.estimate;
  }
  for (const PlacedObject& d : scene.distractors) {
    if (!d.targetColoured()) continue;
    const std::vector<Cell2> cells = d.touchedCells(lib);
    for (const Cell2& c : answer)
      if (std::find(cells.begin(), cells.end(), c) != cells.end()) return true;
  }
  return false;
}

}  // namespace ape
