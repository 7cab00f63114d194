#include "active_pose_estimation/pose/pose_episode.h"

#include <algorithm>

namespace ape {

PoseOptions poseOptionsFrom(const SearchOptions& search) {
  PoseOptions p;
  p.grid = search.grid;
  p.camera = search.camera;
  p.error = search.error;
  p.planner = search.planner;
  // A 3D view holds ~100 voxels: at 3 % flips about three disagree with the true pose, so the
  // belief is rebuilt only beyond six mismatches (the 2D threshold is two of 25 cells).
  p.planner.reinvigoration_log_ratio = 3.0 * search.planner.reinvigoration_log_ratio;
  p.rollout_policy = search.rollout_policy;
  p.rollout_greedy_probability = search.rollout_greedy_probability;
  p.terminal_belief_share = search.terminal_belief_share;
  // terminal_confirmations stays the pose model's own (2): a 3D view sees the object's
  // voxels from several sides, and in the Bullet world a voxel on an edge that one view in
  // three misclassifies kept 3-in-a-row from ever confirming (pose phases of 50 steps).
  return p;
}

PoseGridWorld::PoseGridWorld(const Scene& scene, const ObjectLibrary& lib,
                             const PoseOptions& options, Cell2 agent, uint64_t noise_seed)
    : options_(options), truth_(scene.groundTruth3D(lib)), agent_(agent), rng_(noise_seed) {
  for (int i = 0; i < truth_.size(); ++i)
    if (truth_[i] != CellValue::kEmpty) occupied_.push_back(i);
}

bool PoseGridWorld::move(int action, std::string* error) {
  const Cell2 n = moveCell(agent_, action);
  if (action < 0 || action >= kNumMoves || !options_.grid.contains(n)) {
    if (error) *error = std::string("move ") + actionName(action) + " refused: leaves the grid";
    return false;
  }
  agent_ = n;
  return true;
}

PoseObservation PoseGridWorld::observe() {
  const GridSpec& g = options_.grid;
  const auto pose = cameraPoseOverCell(g, agent_, options_.camera.height_m);
  const std::vector<int> candidates = voxelCandidates(g, pose, options_.camera.intrinsics);
  PoseObservation o;
  o.voxels = visibleVoxels(g, pose, options_.camera.intrinsics, candidates, occupied_,
                           options_.visibility);
  static const CellValue kObservable[3] = {CellValue::kEmpty, CellValue::kObject,
                                           CellValue::kOtherObject};
  for (int v : o.voxels) {
    CellValue value = truth_[v];
    if (value != CellValue::kBlocked && rng_.bernoulli(options_.error.cell_flip_probability)) {
      int k = 0;
      while (kObservable[k] != value) ++k;
      value = kObservable[(k + 1 + rng_.uniformInt(2)) % 3];
    }
    o.values.push_back(value);
  }
  return o;
}

PoseResult runPoseEpisode(const PoseOptions& options, const ObjectLibrary& lib,
                          const Scene& scene, PoseWorld* world, const BeliefHandOff& handoff,
                          PosePrior prior, uint64_t seed,
                          const std::function<void(const PoseStepRecord&)>& on_step) {
  PoseOptions opt = options;
  opt.grid = scene.grid;
  opt.planner.seed = seed;
  const PoseSpace3D poses(lib.get(scene.target.object), opt.placement, opt.grid, scene.obstacles);
  const Cell2 start = world->agentCell();
  PoseModel model(opt, &poses, start, prior == PosePrior::kHandOff ? handoff.map : Grid2D{});
  pomcp::Planner<PoseModel> planner(&model, opt.planner);
  if (prior == PosePrior::kHandOff) {
    model.setPrior(footprintLogPrior(handoff, poses, opt.error));
    planner.setBelief(handOffBelief(handoff, poses, opt.grid.index(start)));
  } else {
    planner.initialiseBelief();
  }
  PoseResult result;
  result.true_voxels = scene.target.voxels(lib);
  std::sort(result.true_voxels.begin(), result.true_voxels.end());

  auto record = [&](int step, int action, const pomcp::UpdateStats& u, double ms) {
    const auto sum = model.summarise(planner.belief());
    if (on_step) {
      PoseStepRecord r;
      r.step = step;
      r.action = action;
      r.agent = model.agentCell();
      r.consistent = u.consistent;
      r.reinvigorated = u.reinvigorated;
      r.rebuilt = u.rebuilt;
      r.distinct_voxel_sets = sum.distinct_voxel_sets;
      r.top_share = sum.top_share;
      r.entropy_bits = sum.entropy_bits;
      r.planning_ms = ms;
      on_step(r);
    }
    return sum;
  };
  auto summary = record(0, -1, planner.update(-1, world->observe()), 0.0);
  while (!summary.terminal && result.steps < opt.max_steps) {
    const int action = planner.plan();
    const double ms = planner.lastPlanStats().elapsed_ms;
    result.planning_ms.push_back(ms);
    std::string error;
    if (!world->move(action, &error)) {
      result.error = error;
      break;
    }
    ++result.steps;
    summary = record(result.steps, action, planner.update(action, world->observe()), ms);
  }
  result.terminal = summary.terminal;
  if (summary.top_hypothesis >= 0) {
    result.estimate = poses[summary.top_hypothesis].pose;
    result.estimated_voxels = result.estimate.voxels(lib);
    std::sort(result.estimated_voxels.begin(), result.estimated_voxels.end());
  }
  result.success = result.terminal && result.estimated_voxels == result.true_voxels;
  return result;
}

}  // namespace ape
