#include "active_pose_estimation/pose/pose_episode.h"

#include <algorithm>

namespace ape {

PoseGridWorld::PoseGridWorld(const Scene& scene, const ObjectLibrary& lib,
                             const SharedOptions& shared, Cell2 agent, uint64_t noise_seed)
    : shared_(shared),
      cameras_(cameraCells(shared.grid, shared.camera)),
      truth_(scene.groundTruth3D(lib)),
      agent_(agent),
      rng_(noise_seed) {
  requireSameGrid(scene.grid, shared.grid, "PoseGridWorld");
  for (int i = 0; i < truth_.size(); ++i)
    if (truth_[i] != CellValue::kEmpty) occupied_.push_back(i);
}

bool PoseGridWorld::move(int action, std::string* error) {
  return cameras_.move(agent_, action, &agent_, error);
}

PoseObservation PoseGridWorld::observe() {
  const GridSpec& g = shared_.grid;
  const auto pose = cameraPoseOverCell(g, agent_, shared_.camera);
  const std::vector<int> candidates = voxelCandidates(g, pose, shared_.camera.intrinsics);
  PoseObservation o;
  o.voxels =
      visibleVoxels(g, pose, shared_.camera.intrinsics, candidates, occupied_, shared_.visibility);
  // An obstacle is grey to the camera: perception calls it another object, as here.
  for (int v : o.voxels)
    o.values.push_back(shared_.error.report(
        truth_[v] == CellValue::kBlocked ? CellValue::kOtherObject : truth_[v], rng_));
  return o;
}

PoseEpisode::PoseEpisode(const SharedOptions& shared, const PoseOptions& options,
                         const Shape& target, Cell2 start, const std::vector<Cell2>& obstacles,
                         uint64_t seed, const BeliefHandOff* handoff, bool plan_actions) {
  pomcp::PlannerOptions planner = options.planner;
  planner.seed = seed;
  poses_ = std::make_unique<PoseSpace3D>(target, options.placement, shared.grid, obstacles);
  model_ = std::make_unique<PoseModel>(shared, options, poses_.get(), start,
                                       handoff ? handoff->map : Grid2D{});
  episode_ = std::make_unique<pomcp::Episode<PoseModel>>(model_.get(), planner, options.max_steps,
                                                         plan_actions);
  episode_->setSettleViews(options.settle_views);
  // Two views in a row that show the target's colour touching the top group: an object of
  // another shape stands where the search sent the phase.
  if (shared.error.same_colour_distractors) episode_->setRefuteViews(kRefuteViews);
  if (handoff) {
    model_->setPrior(footprintLogPrior(*handoff, *poses_, shared.error));
    episode_->startFrom(handOffBelief(*handoff, *poses_, model_->agentIndex()));
  } else {
    episode_->startFromPrior();
  }
}

PlacedObject PoseEpisode::estimatedPose() const {
  const int top = episode_->summary().top_hypothesis;
  return top < 0 ? PlacedObject{} : (*poses_)[top].pose;
}

std::vector<Cell3> PoseEpisode::estimatedVoxels(const ObjectLibrary& lib) const {
  if (episode_->summary().top_hypothesis < 0) return {};
  std::vector<Cell3> v = estimatedPose().voxels(lib);
  std::sort(v.begin(), v.end());
  return v;
}

PoseResult runPoseEpisode(const SharedOptions& shared, const PoseOptions& options,
                          const ObjectLibrary& lib, const Scene& scene, PoseWorld* world,
                          const BeliefHandOff& handoff, PosePrior prior, uint64_t seed,
                          const std::function<void(const pomcp::StepRecord&)>& on_step,
                          const std::function<void(const PoseEpisode&)>& on_end,
                          const std::function<bool()>& cancelled) {
  requireSameGrid(scene.grid, shared.grid, "runPoseEpisode");
  PoseEpisode pose(shared, options, lib.get(scene.target.object), world->agentCell(),
                   scene.obstacles, seed, prior == PosePrior::kHandOff ? &handoff : nullptr);
  if (on_step) pose.episode().setOnStep(on_step);
  pomcp::runEpisode(pose.episode(), *world, cancelled);

  PoseResult result;
  static_cast<pomcp::EpisodeOutcome&>(result) = pomcp::outcomeOf(pose.episode());
  result.true_voxels = scene.target.voxels(lib);
  result.truth_off_grid = scene.target.off_grid.has_value();
  std::sort(result.true_voxels.begin(), result.true_voxels.end());
  result.estimate = pose.estimatedPose();
  result.estimated_voxels = pose.estimatedVoxels(lib);
  if (on_end) on_end(pose);
  return result;
}

}  // namespace ape
