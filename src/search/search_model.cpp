#include "active_pose_estimation/search/search_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <unordered_map>

#include "active_pose_estimation/core/camera.h"

namespace ape {
namespace {
const SearchOptions& validated(const SearchOptions& o) {
  o.validate();
  return o;
}
}  // namespace

SearchModel::SearchModel(const SearchOptions& options, const PoseSpace* poses, Cell2 agent_start,
                         const std::vector<Cell2>& known_blocked)
    : GridHypothesisModel(validated(options).grid, agent_start),
      options_(options),
      poses_(poses),
      num_cells_(options.grid.numCells()),
      active_words_((num_cells_ + 63) / 64),
      log_ratios_(options.error),
      rollout_(makeSearchRollout(options.rollout_policy, options.observation)) {
  if (!poses_ || poses_->size() == 0) throw std::invalid_argument("search model: no pose space");
  const GridSpec& g = options_.grid;
  footprint_.resize(num_cells_);
  footprint_cells_.resize(num_cells_);
  for (int i = 0; i < num_cells_; ++i) {
    const auto pose = cameraPoseOverCell(g, g.cell2(i), options_.camera.height_m);
    footprint_cells_[i] = visibleCells(g, pose, options_.camera.intrinsics);
    for (int v : footprint_cells_[i]) footprint_[i].set(v);
  }
  map_ = Grid2D(g.width, g.height, CellValue::kCandidate);
  for (const Cell2& b : known_blocked) {
    if (!g.contains(b)) continue;
    map_.at(b) = CellValue::kBlocked;
    blocked_.set(g.index(b));
  }
  known_ = blocked_;
  updateViewDistance();
  evidence_ = CellEvidence<CellMask>(num_cells_, options_.terminal_confirmations);
}

pomcp::StepResult SearchModel::step(const State& s, int action, State* next, Rng&) const {
  const int nb = moves().next(s.agent, action);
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
    miss |= obj.words[k] & ~(seen | evidence_.confirmed().words[k]);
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
        for (int a = 0; a < kNumMoves; ++a) {
          const int n = moves().next(c, a);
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
  return rolloutWith(s, std::holds_alternative<RandomRollout>(rollout_),
                     options_.rollout_greedy_probability, rng, [&](const int* legal, int n) {
                       return std::visit(
                           [&](const auto& policy) { return policy(*this, s, legal, n, rng); },
                           rollout_);
                     });
}

int SearchModel::freshCells(int agent, const State& s) const {
  const CellMask& fp = footprint_[agent];
  int fresh = 0;
  for (int w = 0; w < active_words_; ++w)
    fresh += __builtin_popcountll(fp.words[w] & ~(known_.words[w] | s.seen.words[w]));
  return fresh;
}

int SearchModel::unconfirmedObjectCell(const State& s) const {
  const CellMask& obj = (*poses_)[s.hypothesis].footprint;
  const CellMask& confirmed = evidence_.confirmed();
  for (int k = 0; k < active_words_; ++k) {
    const uint64_t todo = obj.words[k] & ~(s.seen.words[k] | confirmed.words[k]);
    if (todo) return k * 64 + __builtin_ctzll(todo);
  }
  return -1;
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

double SearchModel::observationLogLikelihood(const State& s, int action, const Observation& o) const {
  const int agent = after(s.agent, action);
  const CellMask& obj = (*poses_)[s.hypothesis].footprint;
  if (o.kind == ObservationKind::kBinary) {
    return obj.intersects(footprint_[agent]) == o.target_seen ? 0.0 : log_ratios_.binary;
  }
  CellMask seen, object;
  observationMasks(o, &seen, &object);
  const CellMask predicted = obj & seen;
  return log_ratios_.mismatch(andNot(predicted, object).count(), andNot(object, predicted).count());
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
  agent_ = after(agent_, action);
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
    evidence_.report(c, v);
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
    for (int a = 0; a < kNumMoves; ++a) {
      const int nb = moves().next(c, a);
      if (nb >= 0 && view_distance_[nb] < 0) {
        view_distance_[nb] = view_distance_[c] + 1;
        queue.push_back(nb);
      }
    }
  }
}

std::vector<double> SearchModel::hypothesisLogLikelihoods() const {
  std::vector<double> ll(poses_->size(), 0.0);
  for (int h = 0; h < poses_->size(); ++h) {
    const CellMask& obj = (*poses_)[h].footprint;
    if (options_.observation == ObservationKind::kBinary) {
      int wrong = 0;
      for (const View& v : views_) wrong += obj.intersects(v.footprint) != v.target_seen;
      ll[h] = wrong ? wrong * log_ratios_.binary : 0.0;
    } else {
      ll[h] = evidence_.logLikelihood((*poses_)[h].cells, log_ratios_);
    }
  }
  return ll;
}

pomcp::BeliefSummary SearchModel::summarise(const pomcp::Belief<State>& belief) const {
  pomcp::BeliefSummary out =
      pomcp::groupBelief(belief, [&](int h) { return (*poses_)[h].footprint.hash(); });
  if (out.top_hypothesis < 0) return out;
  if (out.top_share + 1e-12 < options_.terminal_belief_share) return out;
  const CellMask& top = (*poses_)[out.top_hypothesis].footprint;
  if (options_.observation == ObservationKind::kGrid) {
    out.terminal = top.subsetOf(evidence_.confirmed());
  } else {
    out.terminal =
        !views_.empty() && views_.back().target_seen && top.subsetOf(views_.back().footprint);
  }
  return out;
}

}  // namespace ape
