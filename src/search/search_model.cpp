#include "active_pose_estimation/search/search_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <unordered_map>

#include "active_pose_estimation/core/camera.h"

namespace ape {
namespace {
CameraCells validatedCameras(const SharedOptions& shared, const SearchOptions& o) {
  shared.validate();
  o.validate(shared);
  return cameraCells(shared.grid, shared.camera);
}
}  // namespace

SearchModel::SearchModel(const SharedOptions& shared, const SearchOptions& options,
                         const PoseSpace* poses, Cell2 agent_start,
                         const std::vector<Cell2>& known_blocked)
    : GridHypothesisModel(shared.grid, validatedCameras(shared, options), agent_start),
      shared_(shared),
      options_(options),
      poses_(poses),
      num_cells_(shared.grid.numCells()),
      cell_moves_(shared.grid),
      active_words_((num_cells_ + 63) / 64),
      log_ratios_(shared.error),
      rollout_(makeSearchRollout(options.rollout_policy, options.observation)) {
  if (!poses_ || poses_->size() == 0) throw std::invalid_argument("search model: no pose space");
  const GridSpec& g = shared_.grid;
  raster_ = sharedViewRaster(shared_.camera, g.cell_size_m, g.levels, shared_.grid_rules);
  const ViewRaster& raster = *raster_;
  const int rc = raster.numCells();
  const int num_agents = cameras().size();
  footprint_.resize(num_agents);
  footprint_cells_.resize(num_agents);
  raster_cell_.assign(static_cast<size_t>(num_agents) * rc, -1);
  for (int i = 0; i < num_agents; ++i) {
    const Cell2 a = cameras().cell(i);
    for (int k = 0; k < rc; ++k) {
      const Cell2 c{a.x + raster.reportedCells()[k].x, a.y + raster.reportedCells()[k].y};
      if (!g.contains(c)) continue;
      raster_cell_[static_cast<size_t>(i) * rc + k] = g.index(c);
      footprint_cells_[i].push_back(g.index(c));
      footprint_[i].set(g.index(c));
    }
    std::sort(footprint_cells_[i].begin(), footprint_cells_[i].end());
  }
  strip_.resize(static_cast<size_t>(num_agents) * kNumMoves);
  for (int i = 0; i < num_agents; ++i)
    for (int a = 0; a < kNumMoves; ++a) {
      const int n = moves().next(i, a);
      if (n >= 0)
        andNot(footprint_[n], footprint_[i]).forEach([&](int c) {
          strip_[i * kNumMoves + a].push_back(c);
        });
    }
  // An object matters to a view when one of its cells is within the raster's radius.
  offset_lo_ = -(raster.radius() + poses_->maxExtent() - 1);
  offset_side_ = 2 * raster.radius() + poses_->maxExtent();
  apparent_.resize(static_cast<size_t>(Shape::kNumOrientations) * offset_side_ * offset_side_);
  log_likelihood_.assign(poses_->size(), 0.0);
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

namespace {
// The observation key of a set of object cells, from their linear indices in ascending order:
// step() and observationKey() hash the same way.
constexpr uint64_t kKeySeed = 0x9E3779B97F4A7C15ull;
inline uint64_t keyStep(uint64_t h, int cell) {
  h ^= static_cast<uint64_t>(cell) + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
  h ^= h >> 31;
  h *= 0xBF58476D1CE4E5B9ull;
  return h ^ (h >> 29);
}
}  // namespace

pomcp::StepResult SearchModel::step(const State& s, int action, State* next, Rng&) const {
  const int nb = moves().next(s.agent, action);
  const CellMask& fp = footprint_[nb];
  const PoseHypothesis& hyp = (*poses_)[s.hypothesis];
  const CellMask& obj = hyp.footprint;
  const Apparent& shown = apparent(nb, s.hypothesis);  // what this view reports as object
  next->hypothesis = s.hypothesis;
  next->agent = nb;
  // The footprint is found where a view showed it as object (a cell under an overhang is
  // shown only from views that see the overhang above it), or the real map confirms it.
  next->shown = s.shown | shown.footprint_bits;
  // Only the words that hold grid cells: the rest are zero in every mask.
  const int W = active_words_;
  uint64_t fresh_words[CellMask::kWords];
  uint64_t outside_view = 0;
  int n_new = 0;
  for (int k = 0; k < W; ++k) {
    const uint64_t fresh = fp.words[k] & ~known_.words[k] & ~s.seen.words[k];
    fresh_words[k] = fresh;
    n_new += __builtin_popcountll(fresh);
    next->seen.words[k] = s.seen.words[k] | fp.words[k];
    outside_view |= obj.words[k] & ~fp.words[k];
  }
  // The object cells of the view: the observation's key, and the newly observed ones.
  const int* cell_of = &raster_cell_[static_cast<size_t>(nb) * raster_->numCells()];
  uint64_t key = kKeySeed;
  int n_disc = 0;
  for (int16_t i : shown.cells) {
    const int c = cell_of[i];
    if (c < 0) continue;
    key = keyStep(key, c);
    n_disc += (fresh_words[c >> 6] >> (c & 63)) & 1;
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
          const int n = cell_moves_.next(c, a);  // the table cell beside it
          if (n < 0) continue;
          const uint64_t bit = uint64_t{1} << (n & 63);
          if ((known_.words[n >> 6] | s.seen.words[n >> 6]) & bit)
            --delta;
          else if (!(fp.words[n >> 6] & bit))
            ++delta;
        }
      }
    }
    r.reward -= R.frontier * delta;
  }
  if (options_.observation == ObservationKind::kGrid) {
    bool found = true;
    const CellMask& confirmed = evidence_.confirmed();
    for (size_t i = 0; i < hyp.cells.size() && found; ++i)
      found = ((next->shown >> i) & 1u) || confirmed.test(hyp.cells[i]);
    r.terminal = found;
    r.observation_key = key;
  } else {
    // A binary detector cannot say which cells are the object: the simulated search ends
    // when the hypothesis is in view and centred under the camera (visual docking), which
    // makes the planner approach and cross the hypotheses rather than stop at first sight.
    r.terminal = nb == hyp.centre && outside_view == 0;
    r.observation_key = shown.seen ? 1 : 2;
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

int SearchModel::unconfirmedObjectCell(const State& s) const {
  const std::vector<int>& cells = (*poses_)[s.hypothesis].cells;
  const CellMask& confirmed = evidence_.confirmed();
  for (size_t i = 0; i < cells.size(); ++i)
    if (!((s.shown >> i) & 1u) && !confirmed.test(cells[i])) return cells[i];
  return -1;
}

const SearchModel::Apparent& SearchModel::apparent(int agent_index, int hypothesis) const {
  static const Apparent kNothing{true, false, {}};
  const PoseHypothesis& h = (*poses_)[hypothesis];
  const Cell2 a = cameras().cell(agent_index);
  const int dx = h.pose.anchor.x - a.x - offset_lo_, dy = h.pose.anchor.y - a.y - offset_lo_;
  if (dx < 0 || dy < 0 || dx >= offset_side_ || dy >= offset_side_) return kNothing;
  Apparent& ap =
      apparent_[(static_cast<size_t>(h.pose.orientation) * offset_side_ + dx) * offset_side_ + dy];
  if (!ap.known) {
    std::vector<Cell3> rel = poses_->orientationCells(h.pose.orientation);
    for (Cell3& c : rel) {
      c.x += dx + offset_lo_;
      c.y += dy + offset_lo_;
    }
    std::vector<int> cells, marginal;
    raster_->objectCells(rel, &cells, &marginal, options_.share_margin);
    ap.cells.assign(cells.begin(), cells.end());
    ap.marginal.assign(marginal.begin(), marginal.end());
    const std::vector<Cell2>& fp = poses_->orientationFootprint(h.pose.orientation);
    for (size_t i = 0; i < fp.size(); ++i) {
      const int k = raster_->cellIndex(Cell2{fp[i].x + dx + offset_lo_, fp[i].y + dy + offset_lo_});
      if (k >= 0 && std::binary_search(cells.begin(), cells.end(), k))
        ap.footprint_bits |= uint32_t{1} << i;
    }
    if (options_.observation == ObservationKind::kBinary) ap.seen = raster_->targetSeen(rel);
    ap.known = true;
  }
  return ap;
}

CellMask SearchModel::gridCells(int agent_index, const std::vector<int16_t>& raster_cells) const {
  CellMask m;
  const int* cell = &raster_cell_[static_cast<size_t>(agent_index) * raster_->numCells()];
  for (int16_t k : raster_cells)
    if (cell[k] >= 0) m.set(cell[k]);
  return m;
}

CellMask SearchModel::apparentCells(int agent_index, int hypothesis) const {
  return gridCells(agent_index, apparent(agent_index, hypothesis).cells);
}

bool SearchModel::apparentlySeen(int agent_index, int hypothesis) const {
  return apparent(agent_index, hypothesis).seen;
}

CellMask SearchModel::marginalCells(int agent_index, int hypothesis) const {
  return gridCells(agent_index, apparent(agent_index, hypothesis).marginal);
}

namespace {
// The cells of a grid observation reported as the target, and as empty (other_object cells
// are in neither: something else stands there, and the target may be hidden behind it).
void observationMasks(const SearchObservation& o, int num_cells, CellMask* object,
                      CellMask* empty) {
  if (o.cells.size() != o.values.size())
    throw std::invalid_argument("search observation: cells and values differ in length");
  for (size_t i = 0; i < o.cells.size(); ++i) {
    const int c = o.cells[i];
    if (c < 0 || c >= num_cells)
      throw std::invalid_argument("search observation: cell index " + std::to_string(c) +
                                  " is off the grid");
    if (o.values[i] == CellValue::kObject)
      object->set(c);
    else if (o.values[i] == CellValue::kEmpty)
      empty->set(c);
  }
}
}  // namespace

double SearchModel::viewLogRatio(int agent_index, int hypothesis, const CellMask& object,
                                 int num_object, const CellMask& empty, bool target_seen) const {
  const Apparent& shown = apparent(agent_index, hypothesis);
  if (options_.observation == ObservationKind::kBinary)
    return shown.seen == target_seen ? 0.0 : log_ratios_.binary;
  // Predicted object cells reported empty are misses; object reports the hypothesis does
  // not explain are false objects.
  const int* cell_of = &raster_cell_[static_cast<size_t>(agent_index) * raster_->numCells()];
  int missed = 0, explained = 0;
  auto m = shown.marginal.begin();  // both ascending
  for (int16_t i : shown.cells) {
    while (m != shown.marginal.end() && *m < i) ++m;
    if (m != shown.marginal.end() && *m == i) continue;  // on the threshold: counted below
    const int c = cell_of[i];
    if (c < 0) continue;
    missed += empty.test(c);
    explained += object.test(c);
  }
  // A cell on the threshold reported as object is explained, and reported empty no miss.
  for (int16_t i : shown.marginal) {
    const int c = cell_of[i];
    if (c >= 0) explained += object.test(c);
  }
  const int unexplained = num_object - explained;
  if (!shared_.error.same_colour_distractors || unexplained <= 1)
    return log_ratios_.mismatch(missed, unexplained);
  // Other objects may show the target's colour, but none touches it: which of the unexplained
  // target cells are beside the footprint.
  CellMask beside = object & poses_->halo(hypothesis);
  if (beside.any()) {  // those it shows (a tall object's top) are its own
    for (const auto* list : {&shown.cells, &shown.marginal})
      for (int16_t i : *list)
        if (cell_of[i] >= 0) beside.reset(cell_of[i]);
  }
  const int n_beside = beside.count();
  return log_ratios_.mismatchApart(missed, n_beside, unexplained - n_beside);
}

namespace {
void checkKind(const SearchObservation& o, ObservationKind expected) {
  if (o.kind != expected)
    throw std::invalid_argument(std::string("search observation: a ") + toString(o.kind) +
                                " observation for a model of " + toString(expected) +
                                " observations");
}
}  // namespace

double SearchModel::observationLogLikelihood(const State& s, int action,
                                             const Observation& o) const {
  checkKind(o, options_.observation);
  CellMask object, empty;
  if (o.kind == ObservationKind::kGrid) observationMasks(o, num_cells_, &object, &empty);
  return viewLogRatio(after(s.agent, action), s.hypothesis, object, object.count(), empty,
                      o.target_seen);
}

uint64_t SearchModel::observationKey(const Observation& o) const {
  if (o.kind == ObservationKind::kBinary) return o.target_seen ? 1 : 2;
  CellMask object, empty;
  observationMasks(o, num_cells_, &object, &empty);
  uint64_t key = kKeySeed;  // as step() does: the object cells in ascending order
  object.forEach([&](int c) { key = keyStep(key, c); });
  return key;
}

void SearchModel::commit(int action, const Observation& o) {
  checkKind(o, options_.observation);
  CellMask object, empty;
  if (o.kind == ObservationKind::kGrid) observationMasks(o, num_cells_, &object, &empty);
  agent_ = after(agent_, action);
  const int num_object = object.count();
  for (int h = 0; h < poses_->size(); ++h)
    log_likelihood_[h] += viewLogRatio(agent_, h, object, num_object, empty, o.target_seen);
  const CellMask& fp = footprint_[agent_];
  if (o.kind == ObservationKind::kBinary) {
    last_view_saw_target_ = o.target_seen;
    known_ |= fp;
    updateViewDistance();
    if (!o.target_seen) {
      fp.forEach([&](int i) {
        if (!blocked_.test(i)) map_[i] = CellValue::kEmpty;
      });
    }
    return;
  }
  views_.push_back(RealView{agent_, object, empty});
  for (size_t i = 0; i < o.cells.size(); ++i) {
    const int c = o.cells[i];
    if (blocked_.test(c) || excluded_.test(c)) continue;  // obstacles, ruled-out objects
    const CellValue v = o.values[i];
    if (v == CellValue::kCandidate) continue;  // "not decided" leaves the cell as it was
    map_[c] = v;
    known_.set(c);
    // Something else in front neither confirms nor refutes the target here.
    if (v != CellValue::kOtherObject) evidence_.report(c, v);
  }
  updateViewDistance();
}

void SearchModel::updateViewDistance() {
  if (options_.rollout_policy != RolloutPolicy::kCoverage) return;  // its only reader
  view_distance_.assign(cameras().size(), -1);
  std::vector<int> queue;
  queue.reserve(cameras().size());
  for (int i = 0; i < cameras().size(); ++i) {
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

bool SearchModel::footprintConfirmed(int hypothesis) const {
  // Per footprint cell, the latest views that show it as object under this hypothesis: the
  // last terminal_confirmations of them must have reported it as object. A view that showed
  // something else there (other_object: the target may be hidden behind it) or did not report
  // the cell is passed over; one that reported it empty breaks the run. A cell that two such
  // views saw as something else, and none as empty since, is hidden from the views so far:
  // it does not hold the search up, as long as another cell of the footprint is confirmed.
  const CellMask& fp = (*poses_)[hypothesis].footprint;
  const int need = options_.terminal_confirmations;
  CellMask todo = andNot(fp, blocked_), confirmed, hidden;
  std::vector<int> run(num_cells_, 0), covered(num_cells_, 0);
  const bool margins = options_.share_margin > 0.0;
  for (auto it = views_.rbegin(); it != views_.rend() && todo.any(); ++it) {
    // A cell on the threshold from this view neither confirms nor breaks a run.
    CellMask shown = apparentCells(it->agent, hypothesis) & todo;
    if (margins) shown = andNot(shown, marginalCells(it->agent, hypothesis));
    shown.forEach([&](int c) {
      if (it->object.test(c)) {
        if (++run[c] >= need) {
          confirmed.set(c);
          todo.reset(c);
        }
      } else if (it->empty.test(c)) {
        todo.reset(c);  // the run is broken: not confirmed
      } else if (!it->object.test(c) && ++covered[c] >= 2 && run[c] == 0) {
        hidden.set(c);  // seen as something else from two views that should show it
        todo.reset(c);
      }
    });
  }
  return confirmed.any() && andNot(fp, blocked_).subsetOf(confirmed | hidden);
}

int SearchModel::excludeObject(const std::vector<Cell2>& cells) {
  for (const Cell2& c : cells) {
    if (!grid().contains(c)) continue;
    const int i = grid().index(c);
    excluded_.set(i);
    map_[i] = CellValue::kBlocked;  // known, and no pose of the target stands there
    known_.set(i);
  }
  updateViewDistance();
  int left = 0;
  for (int h = 0; h < poses_->size(); ++h) {
    const PoseHypothesis& p = (*poses_)[h];
    if (p.footprint.intersects(excluded_) || poses_->halo(h).intersects(excluded_))
      log_likelihood_[h] = -std::numeric_limits<double>::infinity();
    left += std::isfinite(log_likelihood_[h]);
  }
  return left;
}

int SearchModel::touchingTargetCells(int hypothesis) const {
  // Per cell, the views that reported it as the target where h does not show itself, and
  // those that reported it as anything else (empty: other_object may hide the target).
  const CellMask& halo = poses_->halo(hypothesis);
  std::vector<int> object(num_cells_, 0), empty(num_cells_, 0);
  for (const RealView& v : views_) {
    // Those it shows itself in (a tall object's top) are its own.
    CellMask apart = andNot(halo, apparentCells(v.agent, hypothesis));
    if (options_.share_margin > 0.0) apart = andNot(apart, marginalCells(v.agent, hypothesis));
    (v.object & apart).forEach([&](int c) { ++object[c]; });
    (v.empty & apart).forEach([&](int c) { ++empty[c]; });
  }
  int touching = 0;
  // Twice, or in the latest view (a flip blocks only until a view outvotes it).
  const CellMask latest = views_.empty() ? CellMask() : views_.back().object;
  halo.forEach(
      [&](int c) { touching += object[c] > empty[c] && (object[c] >= 2 || latest.test(c)); });
  return touching;
}

pomcp::BeliefSummary SearchModel::summarise(const pomcp::Belief<State>& belief) const {
  pomcp::BeliefSummary out =
      pomcp::groupBelief(belief, [&](int h) { return (*poses_)[h].footprint.hash(); });
  out.known = known_.count();
  if (out.top_hypothesis < 0) return out;
  if (out.top_share + 1e-12 < options_.terminal_belief_share) return out;
  out.concentrated = true;
  const CellMask& top = (*poses_)[out.top_hypothesis].footprint;
  if (options_.observation == ObservationKind::kGrid) {
    out.terminal = footprintConfirmed(out.top_hypothesis);
    // For the settle rule: a footprint cell not yet confirmed that some view reported empty
    // is contradicted; one that other views reported as object is disputed (what flips look
    // like: cells that flips make look like an object are what the confirmations guard
    // against, and the settle rule must not pass them). A cell every view reports empty is
    // what an object between the hypotheses leaves in the best of them.
    const bool margins = options_.share_margin > 0.0;
    andNot(andNot(top, blocked_), evidence_.confirmed()).forEach([&](int c) {
      bool empty = false, object = false;
      for (const RealView& v : views_) {
        if (empty && object) break;
        if (margins && marginalCells(v.agent, out.top_hypothesis).test(c)) continue;
        empty = empty || v.empty.test(c);
        object = object || v.object.test(c);
      }
      out.contradicted_cells += empty;
      out.disputed_cells += empty && object;
    });
    if (shared_.error.same_colour_distractors) {
      // A cell touching the footprint that views reported as the target (where the hypothesis
      // does not show itself): part of a larger object of the target's colour, or a flip
      // until views outvote it. Neither stop rule may end here.
      const int touching = touchingTargetCells(out.top_hypothesis);
      if (touching > 0) out.terminal = false;
      out.disputed_cells += touching;
    }
  } else {
    out.terminal = last_view_saw_target_ && top.subsetOf(footprint_[agent_]);
  }
  return out;
}

}  // namespace ape
