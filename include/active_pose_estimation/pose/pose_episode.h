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
  PoseGridWorld(const Scene& scene, const ObjectLibrary& lib, const PoseOptions& options,
                Cell2 agent, uint64_t noise_seed);
  Cell2 agentCell() const override { return agent_; }
  bool move(int action, std::string* error) override;
  PoseObservation observe() override;

 private:
  PoseOptions options_;
  Grid3D truth_;
  std::vector<int> occupied_;
  Cell2 agent_;
  Rng rng_;
};

class PoseEpisode {
 public:
  // The pose estimation of `target` (options.placement's poses, none on an obstacle) from
  // `start`, planner seeded by `seed`. With a hand-off the belief starts from the search's
  // (and its map is level 0 of the 3D map); without one (nullptr) from the poses consistent
  // with nothing but the grid, the comparison the paper argues against. Passive
  // (plan_actions false): views are used as they come. Throws std::invalid_argument or
  // std::runtime_error (a hand-off that no 3D pose explains).
  PoseEpisode(const PoseOptions& options, const Shape& target, Cell2 start,
              const std::vector<Cell2>& obstacles, uint64_t seed, const BeliefHandOff* handoff,
              bool plan_actions = true);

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
  bool success = false;  // terminal, and the estimated voxels equal the true voxels
  PlacedObject estimate;
  std::vector<Cell3> estimated_voxels, true_voxels;
};

enum class PosePrior { kHandOff, kUniform };

// Runs the pose phase of the scene's target in `world`, from `handoff` (kHandOff) or the
// uniform prior; `cancelled` can end it between steps (pomcp::runEpisode).
PoseResult runPoseEpisode(const PoseOptions& options, const ObjectLibrary& lib, const Scene& scene,
                          PoseWorld* world, const BeliefHandOff& handoff, PosePrior prior,
                          uint64_t seed,
                          const std::function<void(const pomcp::StepRecord&)>& on_step = {},
                          const std::function<bool()>& cancelled = {});

}  // namespace ape
