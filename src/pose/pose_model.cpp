#include "active_pose_estimation/pose/pose_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace ape {

namespace {
// Calls f(k) with the linear index of every voxel of `grid` that touches voxel v (a face, an
// edge or a corner), v itself too.
template <class F>
void forEachTouching(const GridSpec& grid, int v, F&& f) {
  const Cell3 c = grid.cell3(v);
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const Cell3 n{c.x + dx, c.y + dy, c.z + dz};
        if (grid.contains(n)) f(grid.index(n));
      }
}
}  // namespace

PoseSpace3D::PoseSpace3D(const Shape& shape, PlacementSet placement, const GridSpec& grid,
                         const std::vector<Cell2>& blocked_cells) {
  if (grid.numVoxels() > VoxelMask::kCapacity)
    throw std::invalid_argument("pose space: width * height * levels must be at most " +
                                std::to_string(VoxelMask::kCapacity) + " voxels");
  if (grid.numCells() > CellMask::kCapacity)
    throw std::invalid_argument("pose space: the grid has more cells than a CellMask holds");
  for (int o = 0; o < Shape::kNumOrientations; ++o) canonical_[o] = shape.canonicalOrientation(o);
  for (const PlacedObject& p : enumeratePlacements(shape, placement, grid, blocked_cells)) {
    PoseHypothesis3D h;
    h.pose = p;
    for (const Cell3& c : shape.orientation(p.orientation).cells) {
      const Cell3 v{p.anchor.x + c.x, p.anchor.y + c.y, c.z};
      h.voxels.set(grid.index(v));
      h.voxel_list.push_back(grid.index(v));
      h.footprint.set(grid.index(Cell2{v.x, v.y}));
    }
    poses_.push_back(std::move(h));
  }
  if (poses_.empty())
    throw std::invalid_argument("pose space: object '" + shape.name() + "' fits nowhere");
  // The halos after the poses, so that the poses' voxel lists, which every belief update
  // reads, lie together in memory (interleaved with the halos, that update took 7 % longer).
  halo_.reserve(poses_.size());
  for (const PoseHypothesis3D& h : poses_) {
    std::vector<int> halo;
    for (int i : h.voxel_list)
      forEachTouching(grid, i, [&](int k) {
        if (!h.voxels.test(k)) halo.push_back(k);
      });
    std::sort(halo.begin(), halo.end());
    halo.erase(std::unique(halo.begin(), halo.end()), halo.end());
    halo_.push_back(std::move(halo));
  }
}

int PoseSpace3D::find(const PlacedObject& p) const {
  if (p.orientation < 0 || p.orientation >= Shape::kNumOrientations) return -1;
  const int orientation = canonical_[p.orientation];
  for (int i = 0; i < size(); ++i)
    if (poses_[i].pose.orientation == orientation && poses_[i].pose.anchor == p.anchor &&
        poses_[i].pose.object == p.object)
      return i;
  return -1;
}

void PoseOptions::validate() const {
  validatePhase("pose");
  if (rollout_policy != RolloutPolicy::kRandom &&
      rollout_policy != RolloutPolicy::kTowardsHypothesis)
    throw std::invalid_argument("pose.rollout_policy: must be random or towards_hypothesis");
  const std::pair<const char*, double> named[] = {{"action", rewards.action},
                                                  {"reobserve", rewards.reobserve},
                                                  {"terminal", rewards.terminal},
                                                  {"refinement", rewards.refinement}};
  for (const auto& [name, r] : named)
    if (!std::isfinite(r))
      throw std::invalid_argument(std::string("pose.rewards.") + name + ": must be finite");
}

namespace {
CameraCells validatedCameras(const SharedOptions& shared, const PoseOptions& o) {
  shared.validate();
  o.validate();
  return cameraCells(shared.grid, shared.camera);
}
PoseRollout makePoseRollout(RolloutPolicy p) {
  if (p == RolloutPolicy::kRandom) return RandomPoseRollout{};
  return TowardsUnseenVoxelRollout{};
}
}  // namespace

PoseModel::PoseModel(const SharedOptions& shared, const PoseOptions& options,
                     const PoseSpace3D* poses, Cell2 agent_start, const Grid2D& map2d)
    : GridHypothesisModel(shared.grid, validatedCameras(shared, options), agent_start),
      shared_(shared),
      options_(options),
      poses_(poses),
      num_cells_(shared.grid.numCells()),
      active_words_((shared.grid.numVoxels() + 63) / 64),
      log_ratios_(shared.error),
      rollout_(makePoseRollout(options.rollout_policy)) {
  if (!poses_ || poses_->size() == 0) throw std::invalid_argument("pose model: no pose space");
  const GridSpec& g = shared_.grid;
  const int num_agents = cameras().size();
  camera_pose_.resize(num_agents);
  in_view_.resize(num_agents);
  for (int i = 0; i < num_agents; ++i) {
    camera_pose_[i] = cameraPoseOverCell(g, cameras().cell(i), shared_.camera);
    // Candidates: the columns some voxel of which reaches into the image (shared with the
    // grid world and perception).
    in_view_[i] = voxelCandidates(g, camera_pose_[i], shared_.camera.intrinsics);
  }
  log_prior_.assign(poses_->size(), 0.0);

  map_ = Grid3D(g.width, g.height, g.levels, CellValue::kCandidate);
  if (map2d.size() == num_cells_) {
    map_.setLevel(0, map2d);
    for (int i = 0; i < num_cells_; ++i) {
      if (map2d[i] == CellValue::kObject) prior_object_.set(i);
      if (map2d[i] == CellValue::kBlocked)  // an obstacle: a column of every level
        for (int z = 0; z < g.levels; ++z) {
          const Cell2 c = g.cell2(i);
          occluders_.set(g.index(Cell3{c.x, c.y, z}));
          obstacles_.set(g.index(Cell3{c.x, c.y, z}));
        }
    }
  }
  occluders_.forEach([&](int v) { occluder_list_.push_back(v); });
  obstacle_list_ = occluder_list_;
  candidate_columns_.resize(num_agents);
  for (int i = 0; i < num_agents; ++i)
    for (int v : in_view_[i]) {
      const Cell3 c = g.cell3(v);
      candidate_columns_[i].set(g.index(Cell2{c.x, c.y}));
    }
  other_reports_.assign(g.numVoxels(), 0);
  empty_reports_.assign(g.numVoxels(), 0);
  evidence_ = CellEvidence<VoxelMask>(g.numVoxels(), options_.terminal_confirmations);
}

const PoseModel::View& PoseModel::view(int agent, int hypothesis) const {
  const uint64_t key = (static_cast<uint64_t>(agent) << 32) | static_cast<uint32_t>(hypothesis);
  auto it = views_.find(key);
  if (it != views_.end()) return it->second;
  const PoseHypothesis3D& h = (*poses_)[hypothesis];
  View v;
  // The hypothesis hides parts of itself, and the known obstacles hide what is behind them.
  const std::vector<int>* occluders = &h.voxel_list;
  std::vector<int> with_obstacles;
  if (!obstacle_list_.empty()) {
    with_obstacles = h.voxel_list;
    with_obstacles.insert(with_obstacles.end(), obstacle_list_.begin(), obstacle_list_.end());
    occluders = &with_obstacles;
  }
  for (int i : visibleVoxels(grid(), camera_pose_[agent], shared_.camera.intrinsics,
                             in_view_[agent], *occluders, shared_.visibility))
    v.visible.set(i);
  v.object = v.visible & h.voxels;
  return views_.emplace(key, v).first->second;
}

pomcp::StepResult PoseModel::step(const State& s, int action, State* next, Rng&) const {
  const int nb = moves().next(s.agent, action);
  const View& v = view(nb, s.hypothesis);
  // The voxels the phase must see: those some view can show, once known for this hypothesis.
  const VoxelMask& all = (*poses_)[s.hypothesis].voxels;
  const VoxelMask* observable = observableIfKnown(s.hypothesis);
  const VoxelMask& obj = observable ? *observable : all;
  next->hypothesis = s.hypothesis;
  next->agent = nb;
  next->seen = s.seen;
  const int W = active_words_;
  int n_new = 0, n_refined = 0;
  uint64_t miss = 0;
  for (int k = 0; k < W; ++k) {
    const uint64_t fresh = v.visible.words[k] & ~known_.words[k] & ~s.seen.words[k];
    n_new += __builtin_popcountll(fresh);
    // Voxels the map holds as object (from the search) that this hypothesis shows empty.
    n_refined += __builtin_popcountll(v.visible.words[k] & ~s.seen.words[k] &
                                      prior_object_.words[k] & ~all.words[k]);
    const uint64_t seen = s.seen.words[k] | v.visible.words[k];
    next->seen.words[k] = seen;
    miss |= obj.words[k] & ~(seen | evidence_.confirmed().words[k]);
  }
  const PoseRewards& R = options_.rewards;
  pomcp::StepResult r;
  r.reward = R.action + R.refinement * n_refined;
  if (n_new == 0) r.reward += R.reobserve;
  r.terminal = miss == 0;
  if (r.terminal) r.reward += R.terminal;
  r.observation_key = VoxelMask::hashWords(v.object.words.data(), W);
  return r;
}

int TowardsUnseenVoxelRollout::operator()(const PoseModel& m, const PoseState& s) const {
  const GridSpec& g = m.grid();
  const Cell2 at = m.cameras().cell(s.agent), centre = m.cameras().viewCentre();
  const Cell2 a{at.x + centre.x, at.y + centre.y};  // the middle of the view
  int best = -1, best_d = 1 << 30;
  const VoxelMask* observable = m.observableIfKnown(s.hypothesis);
  for (int v : m.poses()[s.hypothesis].voxel_list) {
    if (s.seen.test(v) || m.confirmed().test(v)) continue;
    if (observable && !observable->test(v)) continue;  // no view shows it
    const Cell3 c = g.cell3(v);
    const int d = std::max(std::abs(c.x - a.x), std::abs(c.y - a.y));
    if (d < best_d) {
      best_d = d;
      best = v;
    }
  }
  if (best < 0 || best_d <= 2) return -1;
  const Cell3 t = g.cell3(best);
  return m.cameras().towards(s.agent, m.cameras().toSee(Cell2{t.x, t.y}));
}

int PoseModel::rolloutAction(const State& s, Rng& rng) const {
  return rolloutWith(s, std::holds_alternative<RandomPoseRollout>(rollout_),
                     options_.rollout_greedy_probability, rng, [&](const int*, int) {
                       return std::visit([&](const auto& policy) { return policy(*this, s); },
                                         rollout_);
                     });
}

namespace {
void observationMasks(const PoseObservation& o, int num_voxels, VoxelMask* seen,
                      VoxelMask* object) {
  if (o.voxels.size() != o.values.size())
    throw std::invalid_argument("pose observation: voxels and values differ in length");
  for (size_t i = 0; i < o.voxels.size(); ++i) {
    if (o.voxels[i] < 0 || o.voxels[i] >= num_voxels)
      throw std::invalid_argument("pose observation: voxel index " + std::to_string(o.voxels[i]) +
                                  " is off the grid");
    seen->set(o.voxels[i]);
    if (o.values[i] == CellValue::kObject) object->set(o.voxels[i]);
  }
}
}  // namespace

double PoseModel::observationLogLikelihood(const State& s, int action, const Observation& o) const {
  const int agent = after(s.agent, action);
  VoxelMask seen, object;
  observationMasks(o, shared_.grid.numVoxels(), &seen, &object);
  // Soft equality: only core (object) voxels are compared, on the voxels both views share.
  // An object voxel the hypothesis shows empty, or hides, is a false object voxel.
  const View& v = view(agent, s.hypothesis);
  const VoxelMask predicted = v.object & seen;
  if (!shared_.error.same_colour_distractors)
    return log_ratios_.mismatch(andNot(predicted, object).count(),
                                andNot(object, predicted).count());
  // Object voxels over a blocked cell (an obstacle, or an object of the target's colour that
  // a pose phase refuted: SearchModel::excludeObject) are not the target's.
  return log_ratios_.mismatch(andNot(predicted, object).count(),
                              andNot(andNot(object, predicted), obstacles_).count());
}

uint64_t PoseModel::observationKey(const Observation& o) const {
  VoxelMask seen, object;
  observationMasks(o, shared_.grid.numVoxels(), &seen, &object);
  return VoxelMask::hashWords(object.words.data(), active_words_);
}

void PoseModel::commit(int action, const Observation& o) {
  VoxelMask seen, object;
  observationMasks(o, shared_.grid.numVoxels(), &seen, &object);  // validates
  agent_ = after(agent_, action);
  real_views_.push_back(RealView{agent_, seen});
  for (size_t i = 0; i < o.voxels.size(); ++i) {
    const int v = o.voxels[i];
    const CellValue value = o.values[i];
    if (value == CellValue::kCandidate) continue;
    map_[v] = value;
    known_.set(v);
    if (!evidence_.report(v, value)) prior_object_.reset(v);
    if (value == CellValue::kObject) ever_object_.set(v);
    if (value == CellValue::kOtherObject) ++other_reports_[v];

    if (value == CellValue::kEmpty) ++empty_reports_[v];
    const bool occludes =
        obstacles_.test(v) || (other_reports_[v] >= 2 && other_reports_[v] > empty_reports_[v]);
    if (occludes != occluders_.test(v)) {
      if (occludes)
        occluders_.set(v);
      else
        occluders_.reset(v);
      occluder_list_.clear();
      occluders_.forEach([&](int x) { occluder_list_.push_back(x); });
      observable_.clear();
    }
  }
}

void PoseModel::setPrior(std::vector<double> log_prior) {
  if (static_cast<int>(log_prior.size()) != poses_->size())
    throw std::invalid_argument("pose model: prior has the wrong size");
  log_prior_ = std::move(log_prior);
}

std::vector<double> PoseModel::hypothesisLogLikelihoods() const {
  std::vector<double> ll(poses_->size());
  for (int h = 0; h < poses_->size(); ++h)
    ll[h] = log_prior_[h] + evidence_.logLikelihood((*poses_)[h].voxel_list, log_ratios_);
  return ll;
}

const VoxelMask& PoseModel::observable(int hypothesis) const {
  auto it = observable_.find(hypothesis);
  if (it != observable_.end()) return it->second;
  const PoseHypothesis3D& h = (*poses_)[hypothesis];
  std::vector<int> occluders = h.voxel_list;
  occluders.insert(occluders.end(), occluder_list_.begin(), occluder_list_.end());
  VoxelMask seen;
  for (int a = 0; a < cameras().size(); ++a) {
    if (!h.footprint.intersects(candidate_columns_[a])) continue;
    std::vector<int> candidates;
    for (int v : h.voxel_list)
      if (!seen.test(v) && std::binary_search(in_view_[a].begin(), in_view_[a].end(), v))
        candidates.push_back(v);
    if (candidates.empty()) continue;
    std::sort(candidates.begin(), candidates.end());
    for (int v : visibleVoxels(grid(), camera_pose_[a], shared_.camera.intrinsics, candidates,
                               occluders, shared_.visibility))
      seen.set(v);
  }
  return observable_.emplace(hypothesis, seen).first->second;
}

bool PoseModel::solidTarget(int voxel) const {
  const int n = evidence_.objectReports(voxel);
  return n >= 2 && n > evidence_.otherReports(voxel);
}

VoxelMask PoseModel::targetColouredVoxelsAt(int hypothesis) const {
  VoxelMask reached;
  std::vector<int> queue;
  const PoseHypothesis3D& h = (*poses_)[hypothesis];
  for (const std::vector<int>* start : {&h.voxel_list, &poses_->halo(hypothesis)})
    for (int v : *start)
      if (!reached.test(v) && solidTarget(v)) {
        reached.set(v);
        queue.push_back(v);
      }
  for (size_t head = 0; head < queue.size(); ++head)
    forEachTouching(grid(), queue[head], [&](int k) {
      if (!reached.test(k) && solidTarget(k)) {
        reached.set(k);
        queue.push_back(k);
      }
    });
  return reached;
}

bool PoseModel::anyHypothesisHolds(const VoxelMask& voxels) const {
  // The voxels the views saw as no target twice and never as the target: no pose has them.
  VoxelMask never;
  for (int v = 0; v < grid().numVoxels(); ++v)
    if (evidence_.objectReports(v) == 0 && evidence_.otherReports(v) >= 2) never.set(v);
  for (int h = 0; h < poses_->size(); ++h) {
    const VoxelMask& mine = (*poses_)[h].voxels;
    if (voxels.subsetOf(mine) && !mine.intersects(never)) return true;
  }
  return false;
}

std::vector<Cell2> PoseModel::targetColouredCellsAt(int hypothesis) const {
  const GridSpec& g = grid();
  std::vector<Cell2> cells;
  targetColouredVoxelsAt(hypothesis).forEach([&](int v) {
    const Cell3 c = g.cell3(v);
    cells.push_back(Cell2{c.x, c.y});
  });
  std::sort(cells.begin(), cells.end(),
            [&](const Cell2& a, const Cell2& b) { return g.index(a) < g.index(b); });
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  return cells;
}

pomcp::BeliefSummary PoseModel::summarise(const pomcp::Belief<State>& belief) const {
  pomcp::BeliefSummary out =
      pomcp::groupBelief(belief, [&](int h) { return (*poses_)[h].voxels.hash(); });
  out.known = known_.count();
  if (out.top_hypothesis < 0) return out;
  const int h = out.top_hypothesis;
  VoxelMask need = (*poses_)[h].voxels & observable(h);
  // A voxel the model shows the camera but which the real views, from two of the cells that
  // should show it, neither saw as object nor saw through, and no view ever saw as object, is
  // hidden by something the map does not know (a part of a distractor never seen): no view of
  // it can change the belief.
  const VoxelMask& confirmed = evidence_.confirmed();
  andNot(need, confirmed).forEach([&](int v) {
    if (ever_object_.test(v)) return;
    int hidden = 0;
    for (const RealView& rv : real_views_)
      hidden += view(rv.agent, h).object.test(v) && !rv.listed.test(v);
    if (hidden >= 2) need.reset(v);
  });
  int touching = 0;
  VoxelMask unseen_beside;  // same_colour_distractors only
  int n_unseen_beside = 0;
  if (shared_.error.same_colour_distractors) {
    // A voxel touching the hypothesis that views reported as the target more often than as
    // anything else: part of a larger object of the target's colour, or a flip until a view
    // outvotes it. Neither stop rule may end here, and the planner is asked to look again.
    // Nor before the phase has looked around the object's base: a cell beside its footprint
    // that no view has decided yet (and that two views that should show it did not hide).
    for (int v : poses_->halo(h)) {
      const int object = evidence_.objectReports(v), other = evidence_.otherReports(v);
      if (object + other == 0 && grid().cell3(v).z == 0) {
        int hidden = 0;
        for (const RealView& rv : real_views_)
          hidden += view(rv.agent, h).visible.test(v) && !rv.listed.test(v);
        if (hidden < 2) {
          unseen_beside.set(v);
          ++n_unseen_beside;
        }
      }
      if (object <= other) continue;
      ++touching;
      need.set(v);
    }
    // The solid object there (solidTarget()) is not the target when no hypothesis holds all
    // of it without a voxel the views saw empty: it is larger than any pose, or lies inside
    // one whose other cubes are missing (a flat I under a flat U).
    const VoxelMask object = targetColouredVoxelsAt(h);
    if (object.any()) out.refuted = !anyHypothesisHolds(object);
  }
  // The planner asks for these only.
  observable_[h] = need | (observable(h) & confirmed);
  if (n_unseen_beside > 0) observable_[h] |= unseen_beside;
  if (out.top_share + 1e-12 < options_.terminal_belief_share) return out;
  out.concentrated = true;
  out.terminal = (need & confirmed).any() && need.subsetOf(confirmed);
  if (touching > 0 || n_unseen_beside > 0) out.terminal = false;
  out.disputed_cells += touching + n_unseen_beside;  // nor may the settle rule
  // For the settle rule: a voxel still waited for that some view reported empty (seen
  // through) is contradicted, and disputed when another view reported it as object, as in
  // the search.
  andNot(need, confirmed).forEach([&](int v) {
    if (empty_reports_[v] == 0) return;
    ++out.contradicted_cells;
    out.disputed_cells += ever_object_.test(v);
  });
  return out;
}

}  // namespace ape
