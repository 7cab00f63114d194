// The hierarchy of Hellwig et al.: the 2D search, the hand-off of its belief, the 3D pose
// estimation and the refinement of its result, as one episode, with the named seed streams
// (core/rng.h SeedStream) every random part draws from. ape_experiment runs whole episodes
// through runHierarchy(); the nodes run the same parts across their actions (the hand-off in
// search_node, finalEstimate() in pose_estimation_node, the seed streams in
// find_object_node), and every output and test judges them by hierarchy/success.h.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "active_pose_estimation/config/configuration.h"
#include "active_pose_estimation/core/object_library.h"
#include "active_pose_estimation/core/scene.h"
#include "active_pose_estimation/hierarchy/estimate.h"
#include "active_pose_estimation/hierarchy/success.h"
#include "active_pose_estimation/pose/pose_episode.h"
#include "active_pose_estimation/search/grid_world.h"
#include "active_pose_estimation/search/search_episode.h"

namespace ape {

// Where one episode runs: the search's world and, once the search has ended terminal, the
// pose phase's, which continues where the search left the camera.
class HierarchyWorld {
 public:
  virtual ~HierarchyWorld() = default;
  virtual SearchWorld& search() = 0;
  // Asked after each concluded search round.
  virtual PoseWorld& pose() = 0;
  // After a refuted pose phase (an object of the target's colour and another shape): the
  // search goes on from where the pose phase left the camera, and the next pose phase
  // starts afresh (its points forgotten).
  virtual void resumeSearch() = 0;
  // The target's points (table frame) that the pose phase's views saw, for the refinement;
  // nullptr when the world sees no points (the grid world: the estimate stays discrete).
  virtual const std::vector<Eigen::Vector3d>* targetPoints() const { return nullptr; }
};

// The `grid` world of both phases (search/grid_world.h, pose/pose_episode.h): the scene's
// ground truth through the error model, its flips drawn from the episode seed's
// kWorldNoise and kPoseWorldNoise streams. `shared` must outlive it.
class GridHierarchyWorld : public HierarchyWorld {
 public:
  GridHierarchyWorld(const Scene& scene, const ObjectLibrary& lib, const SharedOptions& shared,
                     ObservationKind kind, uint64_t episode_seed);
  SearchWorld& search() override { return search_; }
  PoseWorld& pose() override;
  void resumeSearch() override;

 private:
  const Scene& scene_;
  const ObjectLibrary& lib_;
  const SharedOptions& shared_;
  uint64_t episode_seed_;
  GridWorld search_;
  std::unique_ptr<PoseGridWorld> pose_;
};

// The colours of a random episode's distractors: other colours than the target's (the
// paper's), all the target's, or each one at even odds.
enum class DistractorColour { kOther, kSame, kMixed };
DistractorColour distractorColourFromString(const std::string& s);  // other | same | mixed
const char* toString(DistractorColour c);

// A random episode's scene: `spec` (its distractor_objects and colours ignored) with
// `distractors` letters drawn from `lib` on the kDistractors stream, the poses on the kScene
// stream of `episode_seed`. A distractor of the target's colour is of another shape than the
// target (and placed apart from every object of that colour).
Scene drawEpisodeScene(RandomSceneSpec spec, int distractors, const ObjectLibrary& lib,
                       uint64_t episode_seed, DistractorColour colours = DistractorColour::kOther);

struct HierarchyOptions {
  bool with_pose = true;  // false: the search alone
  PosePrior pose_prior = PosePrior::kHandOff;
  SuccessRule success;
  std::function<void(const pomcp::StepRecord&)> on_search_step, on_pose_step;
  // Asked before each view; true ends the episode (its phase stops kCancelled).
  std::function<bool()> cancelled;
};

struct HierarchyResult {
  SearchResult search;
  bool pose_ran = false;  // the search ended terminal and the pose phase ran
  PoseResult pose;
  std::optional<PoseEstimate> estimate;  // after the pose phase, when its belief had one
  std::optional<EstimateCheck> check;    // the estimate against the scene's target
  bool refined = false;                  // the world saw points to refine the estimate on
  // Pose phases that found an object of the target's colour and another shape where the
  // search had ended, and the steps they took; after each the search went on
  // (ErrorModel::same_colour_distractors). `pose` is the last phase's.
  int refuted = 0;
  int refuted_pose_steps = 0;
  EpisodeSuccess success;
  double refinement_s = 0.0;  // the final estimate's time (ICP)
  // A phase was cancelled: the episode was cut short and is no result.
  bool cancelled() const {
    return search.stop == pomcp::StopReason::kCancelled ||
           (pose_ran && pose.stop == pomcp::StopReason::kCancelled);
  }
};

// One episode of the scene's target: the search in world.search() (planner seed: the
// kSearchPlanner stream of `episode_seed`); after a terminal search, the hand-off and the
// pose phase in world.pose() (kPosePlanner); then the final estimate and the judgement.
// A pose phase refuted by an object of the target's colour and another shape (pomcp::
// StopReason::kRefuted) rules that object out of the search, which resumes with what is left
// of its budget; at most kMaxRefutedRounds times.
// The scene lies on config.shared.grid (else std::invalid_argument). `config` and `lib` must
// outlive nothing beyond the call.
HierarchyResult runHierarchy(const Configuration& config, const ObjectLibrary& lib,
                             const Scene& scene, HierarchyWorld& world, uint64_t episode_seed,
                             const HierarchyOptions& options = {});
constexpr int kMaxRefutedRounds = 4;

}  // namespace ape
