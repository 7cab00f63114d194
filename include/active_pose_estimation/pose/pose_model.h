// The 3D Active Pose Estimation POMDP (Hellwig et al. §IV-B) as a pomcp::Planner Model.
//
// The 3D map has grid.levels levels over the search grid; level 0 starts as the search's 2D
// map, the others as candidate. A state is (map, agent cell, believed object voxels); as in
// the search model the map is the real context and a simulation state keeps the hypothesis
// (an index into the pose hypotheses), the agent cell and the voxels seen in the simulation.
// Observations are the voxels the camera sees (visibleVoxels: faces, quadrants, occlusion by
// the hypothesis itself); two observations are equal when their core (object) voxels agree
// (the paper's soft equality), so the observation key hashes the core voxels only.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "active_pose_estimation/core/bit_mask.h"
#include "active_pose_estimation/core/camera.h"
#include "active_pose_estimation/core/object_library.h"
#include "active_pose_estimation/core/rng.h"
#include "active_pose_estimation/pomcp/planner.h"
#include "active_pose_estimation/search/search_model.h"

namespace ape {

// Every pose of one object on the grid with its voxels (SPEC §2: resting on the table).
struct PoseHypothesis3D {
  PlacedObject pose;
  VoxelMask voxels;
  CellMask footprint;
  std::vector<int> voxel_list;
};

class PoseSpace3D {
 public:
  PoseSpace3D() = default;
  // Throws std::invalid_argument when the grid has more voxels than a VoxelMask holds or
  // nothing fits.
  PoseSpace3D(const Shape& shape, PlacementSet placement, const GridSpec& grid,
              const std::vector<Cell2>& blocked_cells);
  int size() const { return static_cast<int>(poses_.size()); }
  const PoseHypothesis3D& operator[](int i) const { return poses_[i]; }
  // The index of a pose, or -1.
  int find(const PlacedObject& p) const;

 private:
  std::vector<PoseHypothesis3D> poses_;
};

// R_3D = P_action + P_re-observe + R_terminal + R_refinement (paper §IV-B, SPEC §1).
struct PoseRewards {
  double action = -1.0;
  double reobserve = -2.0;   // when a step sees no voxel it had not seen
  double terminal = 100.0;
  double refinement = 2.0;   // per voxel the map holds as object that is seen empty
};

struct PoseOptions {
  GridSpec grid;
  CameraSpec camera;
  VisibilityOptions visibility;
  PlacementSet placement = PlacementSet::kAny;
  PoseRewards rewards;
  ErrorModel error;  // per-voxel flips
  pomcp::PlannerOptions planner;
  // Rollouts: random, or (any other policy, with rollout_greedy_probability) a move towards
  // the particle's nearest unseen voxel while it is more than two cells away, else random.
  RolloutPolicy rollout_policy = RolloutPolicy::kTowardsHypothesis;
  double rollout_greedy_probability = 1.0;
  double terminal_belief_share = 0.9;
  int terminal_confirmations = 2;
  int max_steps = 50;
  void validate() const;  // throws std::invalid_argument naming the field
};

// A real 3D observation: the voxels seen and their classes (object = a core cell).
struct PoseObservation {
  std::vector<int> voxels;
  std::vector<CellValue> values;
};

struct PoseState {
  int32_t hypothesis = 0;
  int32_t agent = 0;
  VoxelMask seen;  // voxels seen during this simulation
};

class PoseModel {
 public:
  using State = PoseState;
  using Observation = PoseObservation;
  static constexpr int kNumActions = kNumMoves;

  // `poses` must outlive the model. `map2d` is the search's map (level 0 of the 3D map);
  // an empty Grid2D starts every level as candidate.
  PoseModel(const PoseOptions& options, const PoseSpace3D* poses, Cell2 agent_start,
            const Grid2D& map2d = {});

  // ---- the Model interface of pomcp::Planner
  bool isLegal(const State& s, int action) const { return neighbour_[s.agent * 4 + action] >= 0; }
  pomcp::StepResult step(const State& s, int action, State* next, Rng& rng) const;
  int rolloutAction(const State& s, Rng& rng) const;
  double observationLogLikelihood(const State& s, int action, const Observation& o) const;
  uint64_t observationKey(const Observation& o) const;
  void commit(int action, const Observation& o);
  State rebase(const State& s) const;
  void sampleConsistentStates(int n, Rng& rng, std::vector<State>* out) const;

  // ---- the real context
  const Grid3D& map() const { return map_; }
  Cell2 agentCell() const { return options_.grid.cell2(agent_); }
  const PoseSpace3D& poses() const { return *poses_; }
  const PoseOptions& options() const { return options_; }
  // The voxels hypothesis h shows the camera over agent cell a, and which are object.
  struct View {
    VoxelMask visible;
    VoxelMask object;  // visible & the hypothesis's voxels
  };
  const View& view(int agent, int hypothesis) const;
  // A prior log-likelihood per hypothesis added to the evidence (e.g. from the search's map).
  void setPrior(std::vector<double> log_prior);
  std::vector<double> hypothesisLogLikelihoods() const;

  struct BeliefSummary {
    int top_hypothesis = -1;
    double top_share = 0.0;      // share of the top voxel set
    int distinct_voxel_sets = 0;
    double entropy_bits = 0.0;
    bool terminal = false;
  };
  BeliefSummary summarise(const pomcp::Belief<State>& belief) const;

 private:
  double mismatchLogRatio(int missed_object, int false_object) const;

  PoseOptions options_;
  const PoseSpace3D* poses_;
  int num_cells_;
  int active_words_;
  std::vector<int> neighbour_;
  std::vector<Eigen::Isometry3d> camera_pose_;  // per agent cell
  std::vector<std::vector<int>> in_view_;       // per agent cell: voxels in the image
  mutable std::unordered_map<uint64_t, View> views_;  // (agent, hypothesis) -> view
  double log_miss_, log_false_;
  std::vector<double> log_prior_;

  Grid3D map_;
  int agent_;
  VoxelMask known_;            // voxels seen in real observations
  VoxelMask confirmed_object_;
  VoxelMask prior_object_;     // level-0 voxels the 2D map holds as object (for R_refinement)
  std::vector<int> object_streak_;
  // Evidence per voxel: reports as object and as anything else (independent draws).
  std::vector<int> n_object_, n_nonobject_;
  int total_object_reports_ = 0;
};

}  // namespace ape
