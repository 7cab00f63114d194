#include "active_pose_estimation/search/baseline_policies.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <unordered_map>

namespace ape {

namespace {

int manhattan(Cell2 a, Cell2 b) { return std::abs(a.x - b.x) + std::abs(a.y - b.y); }

// The middle of the view from camera cell `agent_index` (the cell itself, looking down).
Cell2 viewMiddle(const SearchModel& m, int agent_index) {
  const Cell2 a = m.cameras().cell(agent_index), c = m.cameras().viewCentre();
  return {a.x + c.x, a.y + c.y};
}

// What is left to do when there is no route (any more): find the unknown, else confirm.
int fallbackMove(const SearchModel& m, const pomcp::BeliefSummary& belief) {
  int a = towardsUnknownMove(m);
  if (a < 0 && belief.top_hypothesis >= 0) a = confirmingMove(m, belief.top_hypothesis);
  if (a < 0) a = moveTowards(m, m.agentCell());  // nothing to do: the first legal move
  return a;
}

// The entropy (bits) of a distribution given by unnormalised weights.
template <class Map>
double entropyBits(const Map& weights, double total) {
  double h = 0.0;
  for (const auto& [key, w] : weights)
    if (w > 0.0) h -= (w / total) * std::log2(w / total);
  return h;
}

}  // namespace

int moveTowards(const SearchModel& m, Cell2 target) {
  const Cell2 here = m.agentCell();
  const int from = m.agentIndex();
  const int dx = target.x - here.x, dy = target.y - here.y;
  const int along_x = dx > 0 ? kEast : kWest, along_y = dy > 0 ? kNorth : kSouth;
  int order[2] = {along_x, along_y};
  if (std::abs(dy) > std::abs(dx)) std::swap(order[0], order[1]);
  const int d = manhattan(here, target);
  for (int a : order)
    if (m.moves().isLegal(from, a) &&
        manhattan(m.cameras().cell(m.moves().next(from, a)), target) < d)
      return a;
  for (int a = 0; a < kNumMoves; ++a)
    if (m.moves().isLegal(from, a)) return a;
  return -1;
}

int towardsUnknownMove(const SearchModel& m) {
  const int from = m.agentIndex();
  const int here = m.viewDistance(from);
  for (int a = 0; a < kNumMoves; ++a) {
    if (!m.moves().isLegal(from, a)) continue;
    const int d = m.viewDistance(m.moves().next(from, a));
    if (d >= 0 && (here < 0 || d < here)) return a;
  }
  return -1;
}

int confirmingMove(const SearchModel& m, int hypothesis) {
  const CellMask& confirmed = m.confirmedCells();
  std::vector<int> open;
  for (int c : m.poses()[hypothesis].cells)
    if (!confirmed.test(c)) open.push_back(c);
  if (open.empty()) return -1;
  const GridSpec& grid = m.grid();
  const int from = m.agentIndex();
  int best = -1, best_shown = 0, best_d = std::numeric_limits<int>::max();
  for (int a = 0; a < kNumMoves; ++a) {
    if (!m.moves().isLegal(from, a)) continue;
    const int to = m.moves().next(from, a);
    const CellMask shown = m.apparentCells(to, hypothesis);
    int n = 0, d = std::numeric_limits<int>::max();
    for (int c : open) {
      n += shown.test(c);
      d = std::min(d, manhattan(viewMiddle(m, to), grid.cell2(c)));
    }
    if (n > best_shown || (n == best_shown && n > 0 && d < best_d)) {
      best = a;
      best_shown = n;
      best_d = d;
    }
  }
  if (best >= 0) return best;
  const Cell2 here = viewMiddle(m, from);
  int nearest = open.front();
  for (int c : open)
    if (manhattan(here, grid.cell2(c)) < manhattan(here, grid.cell2(nearest))) nearest = c;
  return moveTowards(m, m.cameras().cell(m.cameras().toSee(grid.cell2(nearest))));
}

SweepPolicy::SweepPolicy(const SearchModel& m) {
  const GridSpec& grid = m.grid();
  // The view's extent about its camera cell, from the view over the grid's centre: it reaches
  // lo_x cells west (negative: it starts east of the camera's cell, a tilted camera) .. hi_x
  // east, and as much south .. north.
  const Cell2 centre{grid.width / 2, grid.height / 2};
  int lo_x = 0, hi_x = 0, lo_y = 0, hi_y = 0;
  bool first = true;
  for (int c : m.footprintCells(m.cameras().index(centre))) {
    const Cell2 q = grid.cell2(c);
    lo_x = first ? centre.x - q.x : std::max(lo_x, centre.x - q.x);
    hi_x = first ? q.x - centre.x : std::max(hi_x, q.x - centre.x);
    lo_y = first ? centre.y - q.y : std::max(lo_y, centre.y - q.y);
    hi_y = first ? q.y - centre.y : std::max(hi_y, q.y - centre.y);
    first = false;
  }
  if (m.cameras().viewCentre() == Cell2{0, 0}) {  // looking down: the camera's cell is in view
    lo_x = std::max(lo_x, 0), hi_x = std::max(hi_x, 0);
    lo_y = std::max(lo_y, 0), hi_y = std::max(hi_y, 0);
  }
  const int view_h = lo_y + hi_y + 1;
  // Camera cells from which the view stays on the grid (the whole grid where it is wider),
  // among those the camera may be over.
  const Cell2 lo = m.cameras().lowest(), hi = m.cameras().highest();
  const int x0 = std::clamp(std::min(lo_x, grid.width - 1), lo.x, hi.x);
  const int x1 = std::clamp(std::max(x0, grid.width - 1 - hi_x), lo.x, hi.x);
  const int y0 = std::clamp(std::min(lo_y, grid.height - 1), lo.y, hi.y);
  const int y1 = std::clamp(std::max(y0, grid.height - 1 - hi_y), lo.y, hi.y);
  const Cell2 start = m.agentCell();
  const bool from_west = start.x - x0 <= x1 - start.x;
  const bool from_south = start.y - y0 <= y1 - start.y;
  std::vector<int> rows;
  for (int k = 0;; ++k) {
    const int y = from_south ? std::min(y0 + k * view_h, y1) : std::max(y1 - k * view_h, y0);
    rows.push_back(y);
    if (y == (from_south ? y1 : y0)) break;
  }
  bool west = from_west;
  for (int y : rows) {
    route_.push_back(Cell2{west ? x0 : x1, y});
    route_.push_back(Cell2{west ? x1 : x0, y});
    west = !west;
  }
}

int SweepPolicy::next(const SearchModel& m, const pomcp::BeliefSummary& belief) {
  if (belief.concentrated) {  // the model's summary: top share >= terminal_belief_share
    const int a = confirmingMove(m, belief.top_hypothesis);
    if (a >= 0) return a;
  }
  while (at_ < route_.size() && m.agentCell() == route_[at_]) ++at_;
  if (at_ < route_.size()) return moveTowards(m, route_[at_]);
  return fallbackMove(m, belief);
}

std::array<double, kNumMoves> GreedyPolicy::gains(const SearchModel& m,
                                                  const pomcp::Belief<SearchState>& belief) {
  std::array<double, kNumMoves> out;
  out.fill(-1.0);
  const PoseSpace& poses = m.poses();
  const bool binary = m.options().observation == ObservationKind::kBinary;
  // The belief over footprints (what the terminal rule decides on).
  std::unordered_map<uint64_t, double> prior;
  double total = 0.0;
  for (size_t i = 0; i < belief.particles.size(); ++i) {
    prior[poses[belief.particles[i].hypothesis].footprint.hash()] += belief.weights[i];
    total += belief.weights[i];
  }
  if (!(total > 0.0)) return out;
  const double h0 = entropyBits(prior, total);
  const int from = m.agentIndex();
  for (int a = 0; a < kNumMoves; ++a) {
    if (!m.moves().isLegal(from, a)) continue;
    const int to = m.moves().next(from, a);
    // Per predicted view, the weights of the footprints that would show it.
    std::unordered_map<uint64_t, std::unordered_map<uint64_t, double>> by_view;
    std::unordered_map<uint64_t, double> view_weight;
    for (size_t i = 0; i < belief.particles.size(); ++i) {
      const int h = belief.particles[i].hypothesis;
      const uint64_t view = binary ? uint64_t{m.apparentlySeen(to, h)} : m.apparentCells(to, h).hash();
      by_view[view][poses[h].footprint.hash()] += belief.weights[i];
      view_weight[view] += belief.weights[i];
    }
    double after = 0.0;
    for (const auto& [view, footprints] : by_view)
      after += view_weight[view] / total * entropyBits(footprints, view_weight[view]);
    out[a] = std::max(0.0, h0 - after);
  }
  return out;
}

int GreedyPolicy::next(const SearchModel& m, const pomcp::Belief<SearchState>& belief,
                       const pomcp::BeliefSummary& summary) {
  if (summary.concentrated) {
    const int a = confirmingMove(m, summary.top_hypothesis);
    if (a >= 0) return a;
  }
  const std::array<double, kNumMoves> g = gains(m, belief);
  const double best = *std::max_element(g.begin(), g.end());
  if (best > 1e-9) {
    int ties[kNumMoves], n = 0;
    for (int a = 0; a < kNumMoves; ++a)
      if (g[a] >= best - 1e-12) ties[n++] = a;
    return ties[rng_.uniformInt(n)];
  }
  return fallbackMove(m, summary);
}

int OraclePolicy::next(const SearchModel& m, const pomcp::Belief<SearchState>& belief,
                       const pomcp::BeliefSummary& summary) {
  const int a = confirmingMove(m, truth_);
  return a >= 0 ? a : greedy_.next(m, belief, summary);
}

int findTrueHypothesis(const PoseSpace& poses, const Shape& shape, const PlacedObject& truth) {
  if (truth.orientation < 0 || truth.orientation >= Shape::kNumOrientations) return -1;
  const int orientation = shape.canonicalOrientation(truth.orientation);
  for (int i = 0; i < poses.size(); ++i)
    if (poses[i].pose.orientation == orientation && poses[i].pose.anchor == truth.anchor)
      return i;
  return -1;
}

}  // namespace ape
