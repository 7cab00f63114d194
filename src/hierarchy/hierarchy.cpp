#include "active_pose_estimation/hierarchy/hierarchy.h"

#include <chrono>
#include <utility>

#include "active_pose_estimation/core/rng.h"
#include "active_pose_estimation/pose/hand_off.h"

namespace ape {

GridHierarchyWorld::GridHierarchyWorld(const Scene& scene, const ObjectLibrary& lib,
                                       const SharedOptions& shared, ObservationKind kind,
                                       uint64_t episode_seed)
    : scene_(scene),
      lib_(lib),
      shared_(shared),
      episode_seed_(episode_seed),
      search_(scene, lib, shared, kind, Rng::derive(episode_seed, SeedStream::kWorldNoise)) {}

PoseWorld& GridHierarchyWorld::pose() {
  if (!pose_)
    pose_ =
        std::make_unique<PoseGridWorld>(scene_, lib_, shared_, search_.agentCell(),
                                        Rng::derive(episode_seed_, SeedStream::kPoseWorldNoise));
  return *pose_;
}

Scene drawEpisodeScene(RandomSceneSpec spec, int distractors, const ObjectLibrary& lib,
                       uint64_t episode_seed) {
  Rng pick(Rng::derive(episode_seed, SeedStream::kDistractors));
  const auto names = lib.names();
  spec.distractor_objects.clear();
  for (int d = 0; d < distractors; ++d)
    spec.distractor_objects.push_back(names[pick.uniformInt(names.size())]);
  return randomScene(spec, lib, Rng::derive(episode_seed, SeedStream::kScene));
}

HierarchyResult runHierarchy(const Configuration& config, const ObjectLibrary& lib,
                             const Scene& scene, HierarchyWorld& world, uint64_t episode_seed,
                             const HierarchyOptions& options) {
  HierarchyResult r;
  const bool with_pose = options.with_pose;
  BeliefHandOff handoff;
  r.search = runSearchEpisode(
      config.shared, config.search, lib, scene, &world.search(),
      Rng::derive(episode_seed, SeedStream::kSearchPlanner), options.on_search_step,
      [&](const SearchEpisode& e) {
        if (with_pose && pomcp::concluded(e.episode().stopReason())) handoff = makeHandOff(e);
      },
      options.cancelled);
  if (r.search.stop == pomcp::StopReason::kCancelled || !with_pose || !r.search.concluded()) {
    r.success = judgeEpisode(r.search, nullptr, nullptr, options.success);
    return r;
  }
  const std::vector<Eigen::Vector3d>* points = world.targetPoints();
  r.pose = runPoseEpisode(
      config.shared, config.pose, lib, scene, &world.pose(), handoff, options.pose_prior,
      Rng::derive(episode_seed, SeedStream::kPosePlanner), options.on_pose_step,
      [&](const PoseEpisode& e) {
        const auto start = std::chrono::steady_clock::now();
        static const std::vector<Eigen::Vector3d> kNone;
        r.estimate = finalEstimate(e, lib, config.shared.grid.cell_size_m, points ? *points : kNone,
                                   config.perception.icp);
        r.refinement_s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      },
      options.cancelled);
  r.pose_ran = true;
  r.refined = points != nullptr && r.estimate.has_value();
  if (r.estimate)
    r.check = checkEstimate(r.estimate->discrete, r.estimate->voxels, r.estimate->refined.pose,
                            scene.target, lib, config.shared.grid.cell_size_m);
  r.success = judgeEpisode(r.search, &r.pose, r.check ? &*r.check : nullptr, options.success);
  return r;
}

}  // namespace ape
