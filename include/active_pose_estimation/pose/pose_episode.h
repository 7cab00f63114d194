// The pose-estimation phase: its world interface, the grid world with per-voxel errors, and
// the episode loop; and the whole hierarchy (search, hand-off, pose) on one scene.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "active_pose_estimation/core/rng.h"
#include "active_pose_estimation/core/scene.h"
#include "active_pose_estimation/pose/hand_off.h"
#include "active_pose_estimation/pose/pose_model.h"
#include "active_pose_estimation/search/search_episode.h"

namespace ape {

class PoseWorld {
 public:
  virtual ~PoseWorld() = default;
  virtual Cell2 agentCell() const = 0;
  virtual bool move(int action, std::string* error) = 0;
  virtual PoseObservation observe() = 0;
};

// The `grid` world's 3D observation: the voxels the camera sees (occlusion by every object
// and obstacle), each reported as another observable class with probability
// cell_flip_probability.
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

struct PoseStepRecord {
  int step = 0;
  int action = -1;
  Cell2 agent;
  int consistent = 0;
  int reinvigorated = 0;
  bool rebuilt = false;
  int distinct_voxel_sets = 0;
  double top_share = 0.0;
  double entropy_bits = 0.0;
  double planning_ms = 0.0;
};

struct PoseResult {
  bool terminal = false;
  bool success = false;  // the estimated voxels equal the true voxels
  int steps = 0;
  PlacedObject estimate;
  std::vector<Cell3> estimated_voxels, true_voxels;
  std::vector<double> planning_ms;
  std::string error;
};

enum class PosePrior { kHandOff, kUniform };

// Runs the pose phase. With kHandOff the belief starts from `handoff`; with kUniform from
// the poses consistent with nothing but the grid (the comparison the paper argues against).
PoseResult runPoseEpisode(const PoseOptions& options, const ObjectLibrary& lib,
                          const Scene& scene, PoseWorld* world, const BeliefHandOff& handoff,
                          PosePrior prior, uint64_t seed,
                          const std::function<void(const PoseStepRecord&)>& on_step = {});

// Pose options matching search options (grid, camera, error, planner), pose budget 50.
PoseOptions poseOptionsFrom(const SearchOptions& search);

}  // namespace ape
