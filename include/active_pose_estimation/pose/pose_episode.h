// The pose-estimation phase: the grid world with per-voxel errors, a pose episode and what it
// owns (the 3D pose hypotheses, the model, the stepper), and the whole phase in a world.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "active_pose_estimation/core/rng.h"
#include "active_pose_estimation/core/scene.h"
#include "active_pose_estimation/pomcp/episode.h"
#include "active_pose_estimation/pose/hand_off.h"
#include "active_pose_estimation/pose/pose_model.h"

namespace ape {

using PoseWorld = pomcp::EpisodeWorld<PoseObservation>;

// The `grid` world's 3D observation: the voxels the camera sees (occlusion by every object
// and obstacle), each reported through the error model; obstacles as other objects, as
// perception reports their grey.
class PoseGridWorld : public PoseWorld {
 public:
  // `shared` must outlive the world and hold the scene's grid (else std::invalid_argument).
  PoseGridWorld(const Scene& scene, const ObjectLibrary& lib, const SharedOptions& shared,
                Cell2 agent, uint64_t noise_seed);
  PoseGridWorld(const Scene&, const ObjectLibrary&, SharedOptions&&, Cell2, uint64_t) = delete;
  Cell2 agentCell() const override { return agent_; }
  bool move(int action, std::string* error) override;
  PoseObservation observe() override;

 private:
  const SharedOptions& shared_;
  CameraCells cameras_;  // where the camera may go
  Grid3D truth_;
  std::vector<int> occupied_;
  Cell2 agent_;
  Rng rng_;
};

class PoseEpisode {
 public:
  // With ErrorModel::same_colour_distractors, the views in a row after which a top group on
  // an object that no pose of the target holds ends the phase as refuted
  // (BeliefSummary::refuted, pomcp::Episode::setRefuteViews).
  static constexpr int kRefuteViews = 2;

  // The pose estimation of `target` (options.placement's poses, none on an obstacle) from
  // `start`, planner seeded by `seed`. With a hand-off the belief starts from the search's
  // (and its map is level 0 of the 3D map); without one (nullptr) from the poses consistent
  // with nothing but the grid, the comparison the paper argues against. Passive
  // (plan_actions false): views are used as they come. `shared` must outlive the episode.
  // Throws std::invalid_argument or std::runtime_error (a hand-off that no 3D pose explains).
  PoseEpisode(const SharedOptions& shared, const PoseOptions& options, const Shape& target,
              Cell2 start, const std::vector<Cell2>& obstacles, uint64_t seed,
              const BeliefHandOff* handoff, bool plan_actions = true);
  PoseEpisode(SharedOptions&&, const PoseOptions&, const Shape&, Cell2, const std::vector<Cell2>&,
              uint64_t, const BeliefHandOff*, bool = true) = delete;

  pomcp::Decision observe(const PoseObservation& o, Cell2 agent) {
    return episode_->observe(o, agent);
  }
  pomcp::Episode<PoseModel>& episode() { return *episode_; }
  const pomcp::Episode<PoseModel>& episode() const { return *episode_; }
  const PoseModel& model() const { return *model_; }
  const PoseSpace3D& poses() const { return *poses_; }

  // The voxel set holding the most belief: a pose of it and its voxels (sorted); empty
  // before the first view.
  PlacedObject estimatedPose() const;
  std::vector<Cell3> estimatedVoxels(const ObjectLibrary& lib) const;

 private:
  std::unique_ptr<PoseSpace3D> poses_;
  std::unique_ptr<PoseModel> model_;
  std::unique_ptr<pomcp::Episode<PoseModel>> episode_;
};

struct PoseResult : pomcp::EpisodeOutcome {
  PlacedObject estimate;
  std::vector<Cell3> estimated_voxels, true_voxels;  // off the grid: the voxels it covers
  bool truth_off_grid = false;                       // the target lies off the grid
};

enum class PosePrior { kHandOff, kUniform };

// Runs the pose phase of the scene's target in `world`, from `handoff` (kHandOff) or the
// uniform prior (the scene lies on shared.grid, else std::invalid_argument); `on_end` sees the
// finished episode (e.g. for the final estimate); `cancelled` can end it between steps
// (pomcp::runEpisode). Whether it succeeded is the hierarchy's judgement (hierarchy/success.h).
PoseResult runPoseEpisode(const SharedOptions& shared, const PoseOptions& options,
                          const ObjectLibrary& lib, const Scene& scene, PoseWorld* world,
                          const BeliefHandOff& handoff, PosePrior prior, uint64_t seed,
                          const std::function<void(const pomcp::StepRecord&)>& on_step = {},
                          const std::function<void(const PoseEpisode&)>& on_end = {},
                          const std::function<bool()>& cancelled = {});

}  // namespace ape
