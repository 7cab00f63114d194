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
#include <variant>
#include <vector>

#include "active_pose_estimation/core/bit_mask.h"
#include "active_pose_estimation/core/camera.h"
#include "active_pose_estimation/core/cell_evidence.h"
#include "active_pose_estimation/core/grid_moves.h"
#include "active_pose_estimation/core/object_library.h"
#include "active_pose_estimation/core/observation.h"
#include "active_pose_estimation/core/rng.h"
#include "active_pose_estimation/core/scene.h"
#include "active_pose_estimation/pomcp/grid_hypothesis_model.h"
#include "active_pose_estimation/pomcp/hypothesis_belief.h"
#include "active_pose_estimation/pomcp/planner.h"
#include "active_pose_estimation/search/search_options.h"

namespace ape {

// Every pose of one object on the grid with its voxels (resting on the table).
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
  // The grid's voxels that touch pose i's (a corner counts), not its own, ascending: where
  // another object of the target's colour cannot be (ErrorModel::same_colour_distractors).
  // Kept apart from PoseHypothesis3D, which every belief update reads for each pose.
  const std::vector<int>& halo(int i) const { return halo_[i]; }
  // The index of a pose (or of the pose with the same voxels, for a symmetric letter's
  // duplicate orientation), or -1.
  int find(const PlacedObject& p) const;

 private:
  std::vector<PoseHypothesis3D> poses_;
  std::vector<std::vector<int>> halo_;
  int canonical_[Shape::kNumOrientations] = {0, 1, 2, 3, 4, 5, 6, 7};
};

// R_3D = P_action + P_re-observe + R_terminal + R_refinement (paper §IV-B).
struct PoseRewards {
  double action = -1.0;
  double reobserve = -2.0;  // when a step sees no voxel it had not seen
  double terminal = 100.0;
  double refinement = 2.0;  // per voxel the map holds as object that is seen empty
};

struct PoseOptions : PhaseOptions {
  PoseOptions() {  // config/ape.yaml explains these choices
    planner.reinvigoration_log_ratio = -20.7;
  }

  PlacementSet placement = PlacementSet::kAny;
  PoseRewards rewards;
  // rollout_policy: random, or towards_hypothesis (with rollout_greedy_probability): a move
  // towards the particle's nearest unseen voxel while it is more than two cells away.
  // The terminal rule: one voxel set holds terminal_belief_share and all its voxels are
  // confirmed object.
  void validate() const;  // throws std::invalid_argument naming the field
};

using PoseState = pomcp::HypothesisState<VoxelMask>;

class PoseModel;
// The pose model's rollout policies (PoseOptions::rollout_policy), as the search's
// (search/rollout_policies.h): a legal move, or -1 for a random one.
struct RandomPoseRollout {
  int operator()(const PoseModel&, const PoseState&) const { return -1; }
};
struct TowardsUnseenVoxelRollout {
  int operator()(const PoseModel& m, const PoseState& s) const;
};
using PoseRollout = std::variant<RandomPoseRollout, TowardsUnseenVoxelRollout>;

class PoseModel : public pomcp::GridHypothesisModel<PoseModel, PoseState> {
 public:
  using Observation = PoseObservation;

  // `shared` and `poses` must outlive the model. `map2d` is the search's map (level 0 of the
  // 3D map); an empty Grid2D starts every level as candidate. Throws std::invalid_argument on
  // bad options.
  PoseModel(const SharedOptions& shared, const PoseOptions& options, const PoseSpace3D* poses,
            Cell2 agent_start, const Grid2D& map2d = {});
  PoseModel(SharedOptions&&, const PoseOptions&, const PoseSpace3D*, Cell2,
            const Grid2D& = {}) = delete;  // the model keeps a reference

  // ---- the Model interface of pomcp::Planner (isLegal, rebase and sampleConsistentStates:
  // the base)
  pomcp::StepResult step(const State& s, int action, State* next, Rng& rng) const;
  int rolloutAction(const State& s, Rng& rng) const;
  double observationLogLikelihood(const State& s, int action, const Observation& o) const;
  uint64_t observationKey(const Observation& o) const;
  void commit(int action, const Observation& o);

  // ---- the pomcp::Episode interface (and the agent's cell: the base)
  // The terminal rule: one voxel set holds terminal_belief_share and every voxel of it that
  // some view from the grid can show (observable()) is confirmed object. A voxel that no
  // reachable view shows (at the grid's edge, or hidden by its neighbours or by objects the
  // map knows) cannot change the belief any more, so it does not hold the phase up.
  pomcp::BeliefSummary summarise(const pomcp::Belief<State>& belief) const;

  // ---- the real context
  const Grid3D& map() const { return map_; }
  const PoseSpace3D& poses() const { return *poses_; }
  const PoseOptions& options() const { return options_; }
  const SharedOptions& shared() const { return shared_; }
  // The voxels hypothesis h shows the camera over agent cell a, and which are object.
  struct View {
    VoxelMask visible;
    VoxelMask object;  // visible & the hypothesis's voxels
  };
  const View& view(int agent, int hypothesis) const;
  // A prior log-likelihood per hypothesis added to the evidence (e.g. from the search's map).
  void setPrior(std::vector<double> log_prior);
  std::vector<double> hypothesisLogLikelihoods() const;
  // The voxels of hypothesis h that some camera cell of the grid shows, with h itself, the
  // voxels the real map holds as another object (reported so at least twice, and more often
  // than empty) and the known obstacles as occluders. Cached until those occluders change.
  const VoxelMask& observable(int hypothesis) const;
  // The same when it has been computed already, else nullptr (for the planner's inner loop).
  const VoxelMask* observableIfKnown(int hypothesis) const {
    const auto it = observable_.find(hypothesis);
    return it == observable_.end() ? nullptr : &it->second;
  }

  // ---- what the rollout policies look at (and moves(): the base)
  const VoxelMask& confirmed() const { return evidence_.confirmed(); }
  // Whether the real views reported `voxel` as the target twice at least, and more often
  // than as anything else.
  bool solidTarget(int voxel) const;
  // The object of the target's colour at hypothesis h: the solidTarget() voxels connected to
  // h's voxels (a corner counts), and its table cells (sorted). With ErrorModel::
  // same_colour_distractors, what a refuted phase (pomcp::StopReason::kRefuted) found there;
  // empty when no such voxel is on or beside h.
  VoxelMask targetColouredVoxelsAt(int hypothesis) const;
  std::vector<Cell2> targetColouredCellsAt(int hypothesis) const;
  // Whether some hypothesis's voxels hold all of `voxels`, and none that the real views saw
  // as no target twice and never as the target.
  bool anyHypothesisHolds(const VoxelMask& voxels) const;

 private:
  const SharedOptions& shared_;
  PoseOptions options_;
  const PoseSpace3D* poses_;
  int num_cells_;
  int active_words_;
  std::vector<Eigen::Isometry3d> camera_pose_;        // per agent cell
  std::vector<std::vector<int>> in_view_;             // per agent cell: voxels in the image
  mutable std::unordered_map<uint64_t, View> views_;  // (agent, hypothesis) -> view
  ErrorLogRatios log_ratios_;
  PoseRollout rollout_;
  std::vector<double> log_prior_;

  Grid3D map_;              // the real context (and the agent's cell: the base)
  VoxelMask known_;         // voxels seen in real observations
  VoxelMask prior_object_;  // level-0 voxels the 2D map holds as object (for R_refinement)
  // Per-voxel reports; a voxel is confirmed object after terminal_confirmations in a row.
  CellEvidence<VoxelMask> evidence_;
  // Occluders the real context knows: obstacle columns and voxels seen as other objects.
  std::vector<int> other_reports_, empty_reports_;
  VoxelMask obstacles_;  // the obstacle columns of the search's map (blocked cells)
  std::vector<int> obstacle_list_;
  VoxelMask ever_object_;  // voxels some real view reported as the target

  VoxelMask occluders_;
  std::vector<int> occluder_list_;
  std::vector<CellMask> candidate_columns_;  // per agent cell: the columns in_view_ covers
  mutable std::unordered_map<int, VoxelMask> observable_;  // for the current occluders
  struct RealView {
    int agent;
    VoxelMask listed;  // the voxels the observation reported (as anything)
  };
  std::vector<RealView> real_views_;
};

}  // namespace ape
