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

DistractorColour distractorColourFromString(const std::string& s) {
  if (s == "other") return DistractorColour::kOther;
  if (s == "same") return DistractorColour::kSame;
  if (s == "mixed") return DistractorColour::kMixed;
  throw std::invalid_argument("distractor colour: '" + s + "' is not other, same or mixed");
}

const char* toString(DistractorColour c) {
  switch (c) {
    case DistractorColour::kOther:
      return "other";
    case DistractorColour::kSame:
      return "same";
    case DistractorColour::kMixed:
      return "mixed";
  }
  return "?";
}

void GridHierarchyWorld::resumeSearch() {
  if (!pose_) return;
  search_.setAgentCell(pose_->agentCell());
  pose_.reset();
}

Scene drawEpisodeScene(RandomSceneSpec spec, int distractors, const ObjectLibrary& lib,
                       uint64_t episode_seed, DistractorColour colours) {
  Rng pick(Rng::derive(episode_seed, SeedStream::kDistractors));
  const auto names = lib.names();
  // The letters a distractor of the target's colour may be: not the target's shape.
  std::vector<std::string> others;
  for (const std::string& n : names)
    if (!sameShape(lib.get(n), lib.get(spec.object))) others.push_back(n);
  spec.distractor_objects.clear();
  spec.distractor_colours.clear();
  for (int d = 0; d < distractors; ++d) {
    const bool same = colours == DistractorColour::kSame ||
                      (colours == DistractorColour::kMixed && pick.bernoulli(0.5));
    if (same && others.empty())
      throw std::invalid_argument("distractor colour: the library has no other shape than '" +
                                  spec.object + "' for a distractor of the target's colour");
    const auto& from = same ? others : names;
    spec.distractor_objects.push_back(from[pick.uniformInt(from.size())]);
    spec.distractor_colours.push_back(same ? PlacedObject::kTargetColour : "");
  }
  return randomScene(spec, lib, Rng::derive(episode_seed, SeedStream::kScene));
}

HierarchyResult runHierarchy(const Configuration& config, const ObjectLibrary& lib,
                             const Scene& scene, HierarchyWorld& world, uint64_t episode_seed,
                             const HierarchyOptions& options) {
  HierarchyResult r;
  SearchWorld& search_world = world.search();
  const std::unique_ptr<SearchEpisode> searching =
      sceneSearch(config.shared, config.search, lib, scene, search_world.agentCell(),
                  Rng::derive(episode_seed, SeedStream::kSearchPlanner), options.on_search_step);
  SearchEpisode& search = *searching;
  const uint64_t pose_seed = Rng::derive(episode_seed, SeedStream::kPosePlanner);
  const std::vector<Eigen::Vector3d>* points = world.targetPoints();
  for (int round = 0;; ++round) {
    pomcp::runEpisode(search.episode(), search_world, options.cancelled);
    r.search = searchResultOf(search, scene, lib);
    if (r.search.stop == pomcp::StopReason::kCancelled || !options.with_pose ||
        !r.search.concluded()) {
      r.success = judgeEpisode(r.search, nullptr, nullptr, options.success);
      r.success.on_distractor = endedOnDistractor(r.search, nullptr, scene, lib);
      return r;
    }
    const BeliefHandOff handoff = makeHandOff(search);
    std::vector<Cell2> refuted_cells;
    r.estimate.reset();
    r.pose = runPoseEpisode(
        config.shared, config.pose, lib, scene, &world.pose(), handoff, options.pose_prior,
        round == 0 ? pose_seed : Rng::derive(pose_seed, static_cast<uint64_t>(round)),
        options.on_pose_step,
        [&](const PoseEpisode& e) {
          if (e.episode().stopReason() == pomcp::StopReason::kRefuted) {
            refuted_cells = e.model().targetColouredCellsAt(e.episode().summary().top_hypothesis);
            return;
          }
          const auto start = std::chrono::steady_clock::now();
          static const std::vector<Eigen::Vector3d> kNone;
          r.estimate = finalEstimate(e, lib, config.shared.grid.cell_size_m,
                                     points ? *points : kNone, config.perception.icp);
          r.refinement_s =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        },
        options.cancelled);
    r.pose_ran = true;
    if (r.pose.stop != pomcp::StopReason::kRefuted || round + 1 > kMaxRefutedRounds) break;
    // An object of the target's colour and another shape: rule it out, and search on.
    ++r.refuted;
    r.refuted_pose_steps += r.pose.steps;
    if (refuted_cells.empty()) refuted_cells = r.search.estimate;
    if (search.exclude(refuted_cells) == 0) break;
    world.resumeSearch();
  }
  r.refined = points != nullptr && r.estimate.has_value();
  if (r.estimate)
    r.check = checkEstimate(r.estimate->discrete, r.estimate->voxels, r.estimate->refined.pose,
                            scene.target, lib, config.shared.grid.cell_size_m);
  r.success = judgeEpisode(r.search, &r.pose, r.check ? &*r.check : nullptr, options.success);
  r.success.on_distractor = endedOnDistractor(r.search, &r.pose, scene, lib);
  return r;
}

}  // namespace ape
