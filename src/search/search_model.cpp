#include "active_pose_estimation/search/search_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <unordered_map>

#include "active_pose_estimation/core/camera.h"
#include "active_pose_estimation/pomcp/hypothesis_belief.h"

namespace ape {

const char* actionName(int action) {
  switch (action) {
    case kNorth: return "NORTH";
    case kEast: return "EAST";
    case kSouth: return "SOUTH";
    case kWest: return "WEST";
  }
  return "NONE";
}

int actionFromName(const std::string& name) {
  for (int a = 0; a < kNumMoves; ++a)
    if (name == actionName(a)) return a;
  return -1;
}

Cell2 moveCell(Cell2 c, int action) {
  switch (action) {
    case kNorth: return {c.x, c.y + 1};
    case kEast: return {c.x + 1, c.y};
    case kSouth: return {c.x, c.y - 1};
    case kWest: return {c.x - 1, c.y};
  }
  return c;
}

SearchModel::SearchModel(const SearchOptions& options, const PoseSpace* poses, Cell2 agent_start,
                         const std::vector<Cell2>& known_blocked)
    : options_(options),
      poses_(poses),
      num_cells_(options.grid.numCells()),
      active_words_((num_cells_ + 63) / 64) {
  options_.validate();
  if (!poses_ || poses_->size() == 0) throw std::invalid_argument("search model: no pose space");
  if (!options_.grid.contains(agent_start))
    throw std::invalid_argument("search model: agent_start is off the grid");
  const GridSpec& g = options_.grid;
  neighbour_.assign(num_cells_ * 4, -1);
  footprint_.resize(num_cells_);
  footprint_cells_.resize(num_cells_);
  for (int i = 0; i < num_cells_; ++i) {
    const Cell2 c = g.cell2(i);
    for (int a = 0; a < 4; ++a) {
      const Cell2 n = moveCell(c, a);
      if (g.contains(n)) neighbour_[i * 4 + a] = g.index(n);
    }
    const auto pose = cameraPoseOverCell(g, c, options_.camera.height_m);
    footprint_cells_[i] = visibleCells(g, pose, options_.camera.intrinsics);
    for (int v : footprint_cells_[i]) footprint_[i].set(v);
  }
  const double e = options_.error.cell_flip_probability;
  const double e_other = e / (options_.error.num_classes - 1);
  const double tiny = 1e-300;  // e = 0: an exact model; mismatches are impossible (-inf)
  log_miss_ = std::log(std::max(e, tiny)) - std::log(1.0 - e);
  log_false_ = std::log(std::max(e_other, tiny)) - std::log(1.0 - e_other);
  log_binary_ = std::log(std::max(e, tiny)) - std::log(1.0 - e);
  if (e == 0.0) log_miss_ = log_false_ = log_binary_ = -std::numeric_limits<double>::infinity();

  map_ = Grid2D(g.width, g.height, CellValue::kCandidate);
  agent_ = g.index(agent_start);
  for (const Cell2& b : known_blocked) {
    if (!g.contains(b)) continue;
    map_.at(b) = CellValue::kBlocked;
    blocked_.set(g.index(b));
  }
  known_ = blocked_;
  updateViewDistance();
  object_streak_.assign(num_cells_, 0);
  n_object_.assign(num_cells_, 0);
  n_nonobject_.assign(num_cells_, 0);
}

pomcp::StepResult SearchModel::step(const State& s, int action, State* next, Rng&) const {
  const int nb = neighbour_[s.agent * 4 + action];
  const CellMask& fp = footprint_[nb];
  const CellMask& obj = (*poses_)[s.hypothesis].footprint;
  int n_new = 0, n_disc = 0;
  next->hypothesis = s.hypothesis;
  next->agent = nb;
  next->seen = s.seen;
  // Only the words that hold grid cells: the rest are zero in every mask.
  const int W = active_words_;
  uint64_t visible_object[CellMask::kWords], fresh_words[CellMask::kWords];
  uint64_t miss = 0, in_view = 0, outside_view = 0;
  for (int k = 0; k < W; ++k) {
    const uint64_t fresh = fp.words[k] & ~known_.words[k] & ~s.seen.words[k];
    fresh_words[k] = fresh;
    n_new += __builtin_popcountll(fresh);
    n_disc += __builtin_popcountll(fresh & obj.words[k]);
    const uint64_t seen = s.seen.words[k] | fp.words[k];
    next->seen.words[k] = seen;
    miss |= obj.words[k] & ~(seen | confirmed_object_.words[k]);
    visible_object[k] = obj.words[k] & fp.words[k];
    in_view |= visible_object[k];
    outside_view |= obj.words[k] & ~fp.words[k];
  }
  const SearchRewards& R = options_.rewards;
  pomcp::StepResult r;
  r.reward = R.action + R.exploration * n_new + R.discovery * n_disc;
  if (n_new == 0) r.reward += R.reobserve;
  if (R.frontier != 0.0 && n_new > 0 && options_.observation == ObservationKind::kGrid) {
    // The frontier's change, from the new cells alone: an edge to a cell observed before
    // leaves the frontier, an edge to a cell still unobserved joins it.
    int delta = 0;
    for (int k = 0; k < W; ++k) {
      for (uint64_t w = fresh_words[k]; w; w &= w - 1) {
        const int c = k * 64 + __builtin_ctzll(w);
        for (int a = 0; a < 4; ++a) {
          const int n = neighbour_[c * 4 + a];
          if (n < 0) continue;
          const uint64_t bit = uint64_t{1} << (n & 63);
          if ((known_.words[n >> 6] | s.seen.words[n >> 6]) & bit) --delta;
          else if (!(fp.words[n >> 6] & bit)) ++delta;
        }
      }
    }
    r.reward -= R.frontier * delta;
  }
  if (options_.observation == ObservationKind::kGrid) {
    r.terminal = miss == 0;
    r.observation_key = CellMask::hashWords(visible_object, W);
  } else {
    // A binary detector cannot say which cells are the object: the simulated search ends
    // when the hypothesis is in view and centred under the camera (visual docking), which
    // makes the planner approach and cross the hypotheses rather than stop at first sight.
    r.terminal = nb == (*poses_)[s.hypothesis].centre && outside_view == 0;
    r.observation_key = in_view ? 1 : 2;
  }
  if (r.terminal) r.reward += R.terminal;
  return r;
}

int SearchModel::rolloutAction(const State& s, Rng& rng) const {
  int legal[4], n = 0;
  for (int a = 0; a < 4; ++a)
    if (neighbour_[s.agent * 4 + a] >= 0) legal[n++] = a;
  if (n == 0) return -1;
  const RolloutPolicy policy = options_.rollout_policy;
  int act = -1;
  if (policy != RolloutPolicy::kRandom && rng.bernoulli(options_.rollout_greedy_probability)) {
    switch (policy) {
      case RolloutPolicy::kGreedyExploration:
        act = mostNewCellsMove(s, legal, n, rng);
        break;
      case RolloutPolicy::kTowardsHypothesis:
        act = towardsHypothesisMove(s);
        break;
      case RolloutPolicy::kCoverage:
        // Observe what is new next door; with nothing new there, go and find or confirm
        // the particle's object; with that done, head for the nearest view of the unknown.
        // A binary view that sees the target resolves none of its cells, so "new cells"
        // mean little there: the binary search only heads for the hypothesis.
        if (options_.observation == ObservationKind::kGrid)
          act = mostNewCellsMove(s, legal, n, rng);
        if (act < 0) act = towardsHypothesisMove(s);
        if (act < 0) act = towardsUnknownMove(s, legal, n, rng);
        break;
      case RolloutPolicy::kRandom:
        break;
    }
  }
  return act >= 0 ? act : legal[rng.uniformInt(n)];
}

int SearchModel::mostNewCellsMove(const State& s, const int* legal, int n, Rng& rng) const {
  // The move that observes the most cells new to this simulation; ties broken at random.
  int best[4], nb = 0, best_new = 0;
  for (int k = 0; k < n; ++k) {
    const CellMask& fp = footprint_[neighbour_[s.agent * 4 + legal[k]]];
    int fresh = 0;
    for (int w = 0; w < active_words_; ++w)
      fresh += __builtin_popcountll(fp.words[w] & ~(known_.words[w] | s.seen.words[w]));
    if (fresh > best_new) {
      best_new = fresh;
      nb = 0;
    }
    if (fresh == best_new && fresh > 0) best[nb++] = legal[k];
  }
  return nb > 0 ? best[rng.uniformInt(nb)] : -1;
}

int SearchModel::towardsHypothesisMove(const State& s) const {
  // Head for an object cell of the hypothesis that is not yet observed as object: in this
  // simulation, or (confirmed) in the real map.
  const CellMask& obj = (*poses_)[s.hypothesis].footprint;
  int target = -1;
  for (int k = 0; k < active_words_ && target < 0; ++k) {
    const uint64_t todo = obj.words[k] & ~(s.seen.words[k] | confirmed_object_.words[k]);
    if (todo) target = k * 64 + __builtin_ctzll(todo);
  }
  if (target < 0) return -1;
  const Cell2 a = options_.grid.cell2(s.agent), t = options_.grid.cell2(target);
  const int dx = t.x - a.x, dy = t.y - a.y;
  int act = -1;
  if (std::abs(dx) >= std::abs(dy) && dx != 0) act = dx > 0 ? kEast : kWest;
  else if (dy != 0) act = dy > 0 ? kNorth : kSouth;
  return act >= 0 && isLegal(s, act) ? act : -1;
}

int SearchModel::towardsUnknownMove(const State& s, const int* legal, int n, Rng& rng) const {
  // Downhill on the real map's distance to the nearest view that holds an unknown cell
  // (cells this simulation has seen may still draw it); -1 at the bottom.
  const int here = view_distance_[s.agent];
  int down[4], nd = 0;
  for (int k = 0; k < n; ++k) {
    const int d = view_distance_[neighbour_[s.agent * 4 + legal[k]]];
    if (d >= 0 && d < here) down[nd++] = legal[k];
  }
  return nd > 0 ? down[rng.uniformInt(nd)] : -1;
}

namespace {
// The observed cells and those reported as the target, as masks.
void observationMasks(const SearchObservation& o, CellMask* seen, CellMask* object) {
  for (size_t i = 0; i < o.cells.size(); ++i) {
    seen->set(o.cells[i]);
    if (o.values[i] == CellValue::kObject) object->set(o.cells[i]);
  }
}
}  // namespace

double SearchModel::mismatchLogRatio(int missed_object, int false_object) const {
  double lr = 0.0;
  if (missed_object) lr += missed_object * log_miss_;
  if (false_object) lr += false_object * log_false_;
  return lr;
}

double SearchModel::observationLogLikelihood(const State& s, int action, const Observation& o) const {
  int agent = s.agent;
  if (action >= 0 && neighbour_[agent * 4 + action] >= 0) agent = neighbour_[agent * 4 + action];
  const CellMask& obj = (*poses_)[s.hypothesis].footprint;
  if (o.kind == ObservationKind::kBinary) {
    return obj.intersects(footprint_[agent]) == o.target_seen ? 0.0 : log_binary_;
  }
  CellMask seen, object;
  observationMasks(o, &seen, &object);
  const CellMask predicted = obj & seen;
  return mismatchLogRatio(andNot(predicted, object).count(), andNot(object, predicted).count());
}

uint64_t SearchModel::observationKey(const Observation& o) const {
  if (o.kind == ObservationKind::kBinary) return o.target_seen ? 1 : 2;
  CellMask seen, object;
  observationMasks(o, &seen, &object);
  return CellMask::hashWords(object.words.data(), active_words_);  // as step() does
}

void SearchModel::commit(int action, const Observation& o) {
  if (o.cells.size() != o.values.size())
    throw std::invalid_argument("search observation: cells and values differ in length");
  if (action >= 0 && neighbour_[agent_ * 4 + action] >= 0) agent_ = neighbour_[agent_ * 4 + action];
  const CellMask& fp = footprint_[agent_];
  if (o.kind == ObservationKind::kBinary) {
    views_.push_back(View{fp, o.target_seen});
    known_ |= fp;
    updateViewDistance();
    if (!o.target_seen) {
      fp.forEach([&](int i) {
        if (!blocked_.test(i)) map_[i] = CellValue::kEmpty;
      });
    }
    return;
  }
  for (size_t i = 0; i < o.cells.size(); ++i) {
    const int c = o.cells[i];
    if (c < 0 || c >= num_cells_)
      throw std::invalid_argument("search observation: cell index " + std::to_string(c) +
                                  " is off the grid");
    if (blocked_.test(c)) continue;  // obstacles are known
    CellValue v = o.values[i];
    if (v == CellValue::kCandidate) continue;  // "not decided" leaves the cell as it was
    map_[c] = v;
    known_.set(c);
    if (v == CellValue::kObject) {
      ++n_object_[c];
      ++total_object_reports_;
      if (++object_streak_[c] >= options_.terminal_confirmations) confirmed_object_.set(c);
    } else {
      ++n_nonobject_[c];
      object_streak_[c] = 0;
      confirmed_object_.reset(c);
    }
  }
  updateViewDistance();
}

void SearchModel::updateViewDistance() {
  if (options_.rollout_policy != RolloutPolicy::kCoverage) return;  // its only reader
  view_distance_.assign(num_cells_, -1);
  std::vector<int> queue;
  queue.reserve(num_cells_);
  for (int i = 0; i < num_cells_; ++i) {
    uint64_t unknown = 0;
    for (int k = 0; k < active_words_; ++k) unknown |= footprint_[i].words[k] & ~known_.words[k];
    if (unknown) {
      view_distance_[i] = 0;
      queue.push_back(i);
    }
  }
  for (size_t head = 0; head < queue.size(); ++head) {
    const int c = queue[head];
    for (int a = 0; a < 4; ++a) {
      const int nb = neighbour_[c * 4 + a];
      if (nb >= 0 && view_distance_[nb] < 0) {
        view_distance_[nb] = view_distance_[c] + 1;
        queue.push_back(nb);
      }
    }
  }
}

SearchModel::State SearchModel::rebase(const State& s) const {
  State r;
  r.hypothesis = s.hypothesis;
  r.agent = agent_;
  return r;
}

std::vector<double> SearchModel::hypothesisLogLikelihoods() const {
  std::vector<double> ll(poses_->size(), 0.0);
  for (int h = 0; h < poses_->size(); ++h) {
    const CellMask& obj = (*poses_)[h].footprint;
    if (options_.observation == ObservationKind::kBinary) {
      int wrong = 0;
      for (const View& v : views_) wrong += obj.intersects(v.footprint) != v.target_seen;
      ll[h] = wrong ? wrong * log_binary_ : 0.0;
    } else {
      int object_reports_inside = 0, nonobject_reports_inside = 0;
      for (int c : (*poses_)[h].cells) {
        object_reports_inside += n_object_[c];
        nonobject_reports_inside += n_nonobject_[c];
      }
      ll[h] = mismatchLogRatio(nonobject_reports_inside,
                               total_object_reports_ - object_reports_inside);
    }
  }
  return ll;
}

void SearchModel::sampleConsistentStates(int n, Rng& rng, std::vector<State>* out) const {
  pomcp::sampleHypotheses(hypothesisLogLikelihoods(), n, rng, [&](int h) {
    State s;
    s.hypothesis = h;
    s.agent = agent_;
    out->push_back(s);
  });
}

SearchModel::BeliefSummary SearchModel::summarise(const pomcp::Belief<State>& belief) const {
  BeliefSummary out;
  const auto g = pomcp::groupBelief(belief, [&](int h) { return (*poses_)[h].footprint.hash(); });
  out.top_hypothesis = g.top_hypothesis;
  out.top_share = g.top_share;
  out.distinct_footprints = g.distinct;
  out.entropy_bits = g.entropy_bits;
  if (out.top_hypothesis < 0) return out;
  out.top_footprint = (*poses_)[out.top_hypothesis].footprint;
  if (out.top_share + 1e-12 < options_.terminal_belief_share) return out;
  if (options_.observation == ObservationKind::kGrid) {
    out.terminal = out.top_footprint.subsetOf(confirmed_object_);
  } else {
    out.terminal = !views_.empty() && views_.back().target_seen &&
                   out.top_footprint.subsetOf(views_.back().footprint);
  }
  return out;
}

}  // namespace ape
