#include "active_pose_estimation/pose/pose_model.h"

#include "active_pose_estimation/pomcp/hypothesis_belief.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace ape {

PoseSpace3D::PoseSpace3D(const Shape& shape, PlacementSet placement, const GridSpec& grid,
                         const std::vector<Cell2>& blocked_cells) {
  if (grid.numVoxels() > VoxelMask::kCapacity)
    throw std::invalid_argument("pose space: width * height * levels must be at most " +
                                std::to_string(VoxelMask::kCapacity) + " voxels");
  if (grid.numCells() > CellMask::kCapacity)
    throw std::invalid_argument("pose space: the grid has more cells than a CellMask holds");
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
}

int PoseSpace3D::find(const PlacedObject& p) const {
  for (int i = 0; i < size(); ++i)
    if (poses_[i].pose.orientation == p.orientation && poses_[i].pose.anchor == p.anchor &&
        poses_[i].pose.object == p.object)
      return i;
  return -1;
}

void PoseOptions::validate() const {
  grid.validate();
  camera.intrinsics.validate();
  planner.validate();
  if (!(camera.height_m > grid.levels * grid.cell_size_m))
    throw std::invalid_argument("camera.height_m: must be above the top voxel level");
  if (!(error.cell_flip_probability >= 0.0 && error.cell_flip_probability < 0.5))
    throw std::invalid_argument("pose.error.cell_flip_probability: must be in [0, 0.5)");
  if (!(terminal_belief_share > 0.0 && terminal_belief_share <= 1.0))
    throw std::invalid_argument("pose.terminal_belief_share: must be in (0, 1]");
  if (terminal_confirmations < 1)
    throw std::invalid_argument("pose.terminal_confirmations: must be >= 1");
  if (max_steps < 1) throw std::invalid_argument("pose.max_steps: must be >= 1");
  if (!(visibility.min_face_area_px >= 0.0))
    throw std::invalid_argument("pose.min_face_area_px: must be >= 0");
}

PoseModel::PoseModel(const PoseOptions& options, const PoseSpace3D* poses, Cell2 agent_start,
                     const Grid2D& map2d)
    : options_(options),
      poses_(poses),
      num_cells_(options.grid.numCells()),
      active_words_((options.grid.numVoxels() + 63) / 64) {
  options_.validate();
  if (!poses_ || poses_->size() == 0) throw std::invalid_argument("pose model: no pose space");
  const GridSpec& g = options_.grid;
  if (!g.contains(agent_start)) throw std::invalid_argument("pose model: agent_start off the grid");
  neighbour_.assign(num_cells_ * 4, -1);
  camera_pose_.resize(num_cells_);
  in_view_.resize(num_cells_);
  for (int i = 0; i < num_cells_; ++i) {
    const Cell2 c = g.cell2(i);
    for (int a = 0; a < 4; ++a) {
      const Cell2 n = moveCell(c, a);
      if (g.contains(n)) neighbour_[i * 4 + a] = g.index(n);
    }
    camera_pose_[i] = cameraPoseOverCell(g, c, options_.camera.height_m);
    // Candidates: the columns of the table footprint and one cell around it (shared with the
    // grid world and perception).
    in_view_[i] = voxelCandidates(g, camera_pose_[i], options_.camera.intrinsics);
  }
  const double e = options_.error.cell_flip_probability;
  const double e_other = e / (options_.error.num_classes - 1);
  if (e == 0.0) {
    log_miss_ = log_false_ = -std::numeric_limits<double>::infinity();
  } else {
    log_miss_ = std::log(e) - std::log(1.0 - e);
    log_false_ = std::log(e_other) - std::log(1.0 - e_other);
  }
  log_prior_.assign(poses_->size(), 0.0);

  map_ = Grid3D(g.width, g.height, g.levels, CellValue::kCandidate);
  if (map2d.size() == num_cells_) {
    map_.setLevel(0, map2d);
    for (int i = 0; i < num_cells_; ++i)
      if (map2d[i] == CellValue::kObject) prior_object_.set(i);
  }
  agent_ = g.index(agent_start);
  object_streak_.assign(g.numVoxels(), 0);
  n_object_.assign(g.numVoxels(), 0);
  n_nonobject_.assign(g.numVoxels(), 0);
}

const PoseModel::View& PoseModel::view(int agent, int hypothesis) const {
  const uint64_t key = (static_cast<uint64_t>(agent) << 32) | static_cast<uint32_t>(hypothesis);
  auto it = views_.find(key);
  if (it != views_.end()) return it->second;
  const PoseHypothesis3D& h = (*poses_)[hypothesis];
  View v;
  for (int i : visibleVoxels(options_.grid, camera_pose_[agent], options_.camera.intrinsics,
                             in_view_[agent], h.voxel_list, options_.visibility))
    v.visible.set(i);
  v.object = v.visible & h.voxels;
  return views_.emplace(key, v).first->second;
}

pomcp::StepResult PoseModel::step(const State& s, int action, State* next, Rng&) const {
  const int nb = neighbour_[s.agent * 4 + action];
  const View& v = view(nb, s.hypothesis);
  const VoxelMask& obj = (*poses_)[s.hypothesis].voxels;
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
                                      prior_object_.words[k] & ~obj.words[k]);
    const uint64_t seen = s.seen.words[k] | v.visible.words[k];
    next->seen.words[k] = seen;
    miss |= obj.words[k] & ~(seen | confirmed_object_.words[k]);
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

int PoseModel::rolloutAction(const State& s, Rng& rng) const {
  int legal[4], n = 0;
  for (int a = 0; a < 4; ++a)
    if (neighbour_[s.agent * 4 + a] >= 0) legal[n++] = a;
  if (n == 0) return -1;
  if (options_.rollout_policy != RolloutPolicy::kRandom &&
      rng.bernoulli(options_.rollout_greedy_probability)) {
    const GridSpec& g = options_.grid;
    const Cell2 a = g.cell2(s.agent);
    int best = -1, best_d = 1 << 30;
    for (int v : (*poses_)[s.hypothesis].voxel_list) {
      if (s.seen.test(v) || confirmed_object_.test(v)) continue;
      const Cell3 c = g.cell3(v);
      const int d = std::max(std::abs(c.x - a.x), std::abs(c.y - a.y));
      if (d < best_d) {
        best_d = d;
        best = v;
      }
    }
    if (best >= 0 && best_d > 2) {
      const Cell3 t = g.cell3(best);
      const int dx = t.x - a.x, dy = t.y - a.y;
      const int act = std::abs(dx) >= std::abs(dy) ? (dx > 0 ? kEast : kWest)
                                                   : (dy > 0 ? kNorth : kSouth);
      if (neighbour_[s.agent * 4 + act] >= 0) return act;
    }
  }
  return legal[rng.uniformInt(n)];
}

double PoseModel::mismatchLogRatio(int missed_object, int false_object) const {
  double lr = 0.0;
  if (missed_object) lr += missed_object * log_miss_;
  if (false_object) lr += false_object * log_false_;
  return lr;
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
  int agent = s.agent;
  if (action >= 0 && neighbour_[agent * 4 + action] >= 0) agent = neighbour_[agent * 4 + action];
  VoxelMask seen, object;
  observationMasks(o, options_.grid.numVoxels(), &seen, &object);
  // Soft equality: only core (object) voxels are compared, on the voxels both views share.
  // An object voxel the hypothesis shows empty, or hides, is a false object voxel.
  const View& v = view(agent, s.hypothesis);
  const VoxelMask predicted = v.object & seen;
  return mismatchLogRatio(andNot(predicted, object).count(), andNot(object, predicted).count());
}

uint64_t PoseModel::observationKey(const Observation& o) const {
  VoxelMask seen, object;
  observationMasks(o, options_.grid.numVoxels(), &seen, &object);
  return VoxelMask::hashWords(object.words.data(), active_words_);
}

void PoseModel::commit(int action, const Observation& o) {
  VoxelMask seen, object;
  observationMasks(o, options_.grid.numVoxels(), &seen, &object);  // validates
  if (action >= 0 && neighbour_[agent_ * 4 + action] >= 0) agent_ = neighbour_[agent_ * 4 + action];
  for (size_t i = 0; i < o.voxels.size(); ++i) {
    const int v = o.voxels[i];
    const CellValue value = o.values[i];
    if (value == CellValue::kCandidate) continue;
    map_[v] = value;
    known_.set(v);
    if (value == CellValue::kObject) {
      ++n_object_[v];
      ++total_object_reports_;
      if (++object_streak_[v] >= options_.terminal_confirmations) confirmed_object_.set(v);
    } else {
      ++n_nonobject_[v];
      confirmed_object_.reset(v);
      prior_object_.reset(v);
      object_streak_[v] = 0;
    }
  }
}

PoseModel::State PoseModel::rebase(const State& s) const {
  State r;
  r.hypothesis = s.hypothesis;
  r.agent = agent_;
  return r;
}

void PoseModel::setPrior(std::vector<double> log_prior) {
  if (static_cast<int>(log_prior.size()) != poses_->size())
    throw std::invalid_argument("pose model: prior has the wrong size");
  log_prior_ = std::move(log_prior);
}

std::vector<double> PoseModel::hypothesisLogLikelihoods() const {
  std::vector<double> ll(poses_->size());
  for (int h = 0; h < poses_->size(); ++h) {
    int object_inside = 0, nonobject_inside = 0;
    for (int v : (*poses_)[h].voxel_list) {
      object_inside += n_object_[v];
      nonobject_inside += n_nonobject_[v];
    }
    ll[h] = log_prior_[h] + mismatchLogRatio(nonobject_inside, total_object_reports_ - object_inside);
  }
  return ll;
}

void PoseModel::sampleConsistentStates(int n, Rng& rng, std::vector<State>* out) const {
  pomcp::sampleHypotheses(hypothesisLogLikelihoods(), n, rng, [&](int h) {
    State s;
    s.hypothesis = h;
    s.agent = agent_;
    out->push_back(s);
  });
}

PoseModel::BeliefSummary PoseModel::summarise(const pomcp::Belief<State>& belief) const {
  BeliefSummary out;
  const auto g = pomcp::groupBelief(belief, [&](int h) { return (*poses_)[h].voxels.hash(); });
  out.top_hypothesis = g.top_hypothesis;
  out.top_share = g.top_share;
  out.distinct_voxel_sets = g.distinct;
  out.entropy_bits = g.entropy_bits;
  if (out.top_hypothesis < 0) return out;
  out.terminal = out.top_share + 1e-12 >= options_.terminal_belief_share &&
                 (*poses_)[out.top_hypothesis].voxels.subsetOf(confirmed_object_);
  return out;
}

}  // namespace ape
