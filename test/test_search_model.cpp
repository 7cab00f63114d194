// The 2D search model: footprints, generative step, rewards, belief update, re-invigoration.
#include <gtest/gtest.h>

#include <set>

#include "active_pose_estimation/search/grid_world.h"
#include "active_pose_estimation/search/search_episode.h"

namespace ape {
namespace {

ObjectLibrary lib() {
  return ObjectLibrary::loadString(
      "objects:\n  - {name: L, glyph: ['#.', '#.', '##']}\n  - {name: I, glyph: ['#', '#', '#']}\n");
}

struct World2D {
  ObjectLibrary objects = lib();
  SharedOptions shared;
  SearchOptions options;
  PoseSpace poses;
  std::unique_ptr<SearchModel> model;
  explicit World2D(double flip = 0.03, std::vector<Cell2> blocked = {}, std::string object = "L",
                   ObservationKind kind = ObservationKind::kGrid) {
    shared.error.cell_flip_probability = flip;
    options.observation = kind;
    poses = PoseSpace(objects.get(object), PlacementSet::kFlat, shared.grid, blocked);
    model = std::make_unique<SearchModel>(shared, options, &poses, Cell2{0, 0}, blocked);
  }
  int find(Cell2 anchor, int orientation) const {
    for (int i = 0; i < poses.size(); ++i)
      if (poses[i].pose.anchor == anchor && poses[i].pose.orientation == orientation) return i;
    return -1;
  }
  SearchObservation truthObservation(const Scene& scene, int agent_index) const {
    SharedOptions noiseless = shared;
    noiseless.error.cell_flip_probability = 0.0;
    GridWorld w(scene, objects, noiseless, options.observation, 1);
    std::string err;
    const Cell2 target = shared.grid.cell2(agent_index);
    while (w.agentCell().x < target.x) w.move(kEast, &err);
    while (w.agentCell().y < target.y) w.move(kNorth, &err);
    return w.observe();
  }
};

TEST(SearchModel, FootprintsAndLegalMoves) {
  World2D s;
  const GridSpec& g = s.shared.grid;
  EXPECT_EQ(s.model->footprint(g.index(Cell2{0, 0})).count(), 9);
  EXPECT_EQ(s.model->footprint(g.index(Cell2{10, 10})).count(), 25);
  EXPECT_EQ(s.model->footprint(g.index(Cell2{19, 10})).count(), 15);
  SearchState st;
  st.agent = g.index(Cell2{0, 0});
  EXPECT_TRUE(s.model->isLegal(st, kNorth));
  EXPECT_TRUE(s.model->isLegal(st, kEast));
  EXPECT_FALSE(s.model->isLegal(st, kSouth));
  EXPECT_FALSE(s.model->isLegal(st, kWest));
  // Flat L: 4 orientations, each 2 x 3 or 3 x 2 -> 4 * 18 * 19 anchors.
  EXPECT_EQ(s.poses.size(), 4 * 18 * 19);
  World2D blocked(0.03, {Cell2{5, 5}});
  EXPECT_LT(blocked.poses.size(), s.poses.size());
  for (const auto& p : blocked.poses.poses()) EXPECT_FALSE(p.footprint.test(g.index(Cell2{5, 5})));
}

TEST(SearchModel, GenerativeStepRewardsAndTerminal) {
  World2D s;
  s.options.rewards = SearchRewards{-1.0, 1.0, 5.0, -2.0, 100.0};  // the values below assume these
  s.model = std::make_unique<SearchModel>(s.shared, s.options, &s.poses, Cell2{0, 0});
  const GridSpec& g = s.shared.grid;
  Rng rng(1);
  // After the first real view from (0, 0) (cells x, y in 0..2, nothing there) ...
  Scene empty_scene;
  empty_scene.target = PlacedObject{"L", 0, Cell2{15, 15}};
  s.model->commit(-1, s.truthObservation(empty_scene, g.index(Cell2{0, 0})));
  // ... a hypothesis with a cell at (3, 1): L at anchor (3, 1) orientation 0 has (3,1),(4,1),(3,2),(3,3).
  const int h = s.find(Cell2{3, 1}, 0);
  ASSERT_GE(h, 0);
  SearchState st = s.model->rebase(SearchState{h, 0, {}});
  SearchState next;
  // EAST to (1, 0): new column x = 3, y = 0..2 (3 cells), of which (3,1), (3,2) are the object.
  auto r = s.model->step(st, kEast, &next, rng);
  EXPECT_DOUBLE_EQ(r.reward, -1.0 + 3 * 1.0 + 2 * 5.0);
  EXPECT_FALSE(r.terminal);
  EXPECT_EQ(next.agent, g.index(Cell2{1, 0}));
  // WEST back: nothing new -> P_action + P_re-observe.
  SearchState back;
  r = s.model->step(next, kWest, &back, rng);
  EXPECT_DOUBLE_EQ(r.reward, -1.0 - 2.0);
  // Walk until all four cells are seen: NORTH to (1,1) sees y = 3 -> (3,3) seen, (4,1) not yet
  // (x = 4 needs the agent at x >= 2).
  SearchState a, b;
  s.model->step(next, kNorth, &a, rng);
  r = s.model->step(a, kEast, &b, rng);  // agent (2,1): x 0..4 -> (4,1) seen
  EXPECT_TRUE(r.terminal);
  EXPECT_DOUBLE_EQ(r.reward, -1.0 + 4 * 1.0 + 1 * 5.0 + 100.0);  // column x = 4, y 0..3
}

TEST(SearchModel, CoverageShapingChargesForLeavingAStripBehind) {
  // Cells x = 14..18 are observed in every row; column 19 and x < 14 are not. From (16, 10),
  // EAST and WEST both observe 5 new cells, but EAST closes the strip along the edge (the
  // frontier loses 5 edges between x = 18 and 19 and gains 2 above and below) while WEST
  // pushes a 1-cell-wide bay into the unobserved side (5 edges move, 2 are added).
  ObjectLibrary objects = lib();
  const SharedOptions shared;
  SearchOptions o;
  o.rewards = SearchRewards{-1.0, 1.0, 5.0, -2.0, 100.0};
  const GridSpec& g = shared.grid;
  SearchObservation swath;
  for (int y = 0; y < g.height; ++y)
    for (int x = 14; x <= 18; ++x) {
      swath.cells.push_back(g.index(Cell2{x, y}));
      swath.values.push_back(CellValue::kEmpty);
    }
  PoseSpace poses(objects.get("L"), PlacementSet::kFlat, g, {});
  for (const auto& c : poses[0].cells) ASSERT_LT(g.cell2(c).x, 13);  // never in these views
  auto reward = [&](double frontier, int action) {
    o.rewards.frontier = frontier;
    SearchModel m(shared, o, &poses, Cell2{16, 10});
    m.commit(-1, swath);
    SearchState st = m.rebase(SearchState{0, 0, {}});
    SearchState next;
    Rng rng(1);
    return m.step(st, action, &next, rng).reward;
  };
  EXPECT_DOUBLE_EQ(reward(0.0, kEast), reward(0.0, kWest));  // 5 new cells either way
  EXPECT_DOUBLE_EQ(reward(0.0, kEast), -1.0 + 5 * 1.0);
  EXPECT_DOUBLE_EQ(reward(4.0, kEast), -1.0 + 5 * 1.0 + 4.0 * 3);  // frontier 3 shorter
  EXPECT_DOUBLE_EQ(reward(4.0, kWest), -1.0 + 5 * 1.0 - 4.0 * 2);  // frontier 2 longer
  // Standing still (NORTH then SOUTH back, nothing new) changes nothing.
  o.rewards.frontier = 4.0;
  SearchModel m(shared, o, &poses, Cell2{16, 10});
  m.commit(-1, swath);
  SearchState a = m.rebase(SearchState{0, 0, {}}), b, c;
  Rng rng(1);
  m.step(a, kNorth, &b, rng);
  EXPECT_DOUBLE_EQ(m.step(b, kSouth, &c, rng).reward, -1.0 - 2.0);
  // The binary search has no shaping: a binary view resolves nothing where it sees the target.
  o.observation = ObservationKind::kBinary;
  SearchModel mb(shared, o, &poses, Cell2{16, 10});
  SearchObservation none;
  none.kind = ObservationKind::kBinary;
  mb.commit(-1, none);
  SearchState sb = mb.rebase(SearchState{0, 0, {}}), nb;
  const double rb = mb.step(sb, kWest, &nb, rng).reward;
  o.rewards.frontier = 0.0;
  SearchModel mb0(shared, o, &poses, Cell2{16, 10});
  mb0.commit(-1, none);
  EXPECT_DOUBLE_EQ(rb, mb0.step(mb0.rebase(SearchState{0, 0, {}}), kWest, &nb, rng).reward);
}

TEST(SearchModel, BeliefUpdateKeepsExactlyTheConsistentStates) {
  World2D s(0.0);  // an exact error model: a mismatch is impossible
  const GridSpec& g = s.shared.grid;
  // Truth: an L that the first view sees partly: anchor (1, 2) orientation 0 -> (1,2),(2,2),(1,3),(1,4).
  Scene scene;
  scene.target = PlacedObject{"L", 0, Cell2{1, 2}};
  const SearchObservation o = s.truthObservation(scene, g.index(Cell2{0, 0}));
  pomcp::PlannerOptions po;
  po.num_particles = s.poses.size();
  po.reinvigoration_fraction = 0.0;
  SearchPlanner planner(s.model.get(), po);
  pomcp::Belief<SearchState> all;
  for (int i = 0; i < s.poses.size(); ++i) all.particles.push_back(SearchState{i, 0, {}});
  planner.setBelief(all);
  const auto stats = planner.update(-1, o);
  EXPECT_FALSE(stats.rebuilt);
  // The consistent set, by brute force: cells of the view that are object == hypothesis cells in view.
  CellMask view, seen_object;
  for (size_t i = 0; i < o.cells.size(); ++i) {
    view.set(o.cells[i]);
    if (o.values[i] == CellValue::kObject) seen_object.set(o.cells[i]);
  }
  std::set<int> expected;
  for (int i = 0; i < s.poses.size(); ++i)
    if ((s.poses[i].footprint & view) == seen_object) expected.insert(i);
  std::set<int> kept;
  for (const auto& p : planner.belief().particles) kept.insert(p.hypothesis);
  EXPECT_EQ(kept, expected);
  EXPECT_EQ(stats.consistent, static_cast<int>(expected.size()));
  EXPECT_TRUE(expected.count(s.find(Cell2{1, 2}, 0)));
}

TEST(SearchModel, NoisyObservationKeepsTheTrueStateOnAFlippedCell) {
  // With 3 % flips, an exact match over 25 cells would reject the truth on about half the
  // steps; the likelihood weighting keeps it, just less weighted than a perfect match.
  World2D s(0.03);
  const GridSpec& g = s.shared.grid;
  Scene scene;
  scene.target = PlacedObject{"L", 0, Cell2{1, 2}};
  SearchObservation o = s.truthObservation(scene, g.index(Cell2{0, 0}));
  // Flip one empty cell of the view to object.
  for (size_t i = 0; i < o.cells.size(); ++i)
    if (o.values[i] == CellValue::kEmpty) {
      o.values[i] = CellValue::kObject;
      break;
    }
  const SearchState truth{s.find(Cell2{1, 2}, 0), g.index(Cell2{0, 0}), {}};
  const double lr = s.model->observationLogLikelihood(truth, -1, o);
  EXPECT_LT(lr, 0.0);
  EXPECT_GT(lr, -6.9);  // above the rebuild threshold
  const SearchState far{s.find(Cell2{10, 10}, 0), g.index(Cell2{0, 0}), {}};
  EXPECT_LT(s.model->observationLogLikelihood(far, -1, o), lr);  // misses 3 seen cells
}

TEST(SearchModel, ReinvigoratesWhenEveryParticleDies) {
  World2D s(0.0);
  const GridSpec& g = s.shared.grid;
  Scene scene;
  scene.target = PlacedObject{"L", 0, Cell2{1, 0}};
  const SearchObservation o = s.truthObservation(scene, g.index(Cell2{0, 0}));
  pomcp::PlannerOptions po;
  po.num_particles = 50;
  po.reinvigoration_fraction = 0.0;
  SearchPlanner planner(s.model.get(), po);
  // Every particle believes in an L far away: the observation is impossible for all of them.
  pomcp::Belief<SearchState> wrong;
  wrong.particles.assign(50, SearchState{s.find(Cell2{15, 15}, 0), 0, {}});
  planner.setBelief(wrong);
  planner.plan();  // a tree grown from the wrong belief, as an episode would have
  const auto stats = planner.update(-1, o);
  EXPECT_TRUE(stats.rebuilt);
  EXPECT_EQ(stats.consistent, 0);
  ASSERT_EQ(planner.belief().particles.size(), 50u);
  double wsum = 0;
  for (double w : planner.belief().weights) wsum += w;
  EXPECT_NEAR(wsum, 1.0, 1e-9);
  // Every new particle agrees with the map: its cells in the first view are the seen object cells.
  for (const auto& p : planner.belief().particles) {
    EXPECT_EQ(s.model->observationLogLikelihood(p, -1, o), 0.0);
  }
  // The planner plans from the rebuilt belief, in a tree of its own (the wrong belief's is
  // gone): all N_sim simulations from the real cell (0, 0), whose only legal moves are NORTH and
  // EAST, and it returns one of them.
  const int action = planner.plan();
  EXPECT_TRUE(action == kNorth || action == kEast) << "action " << action << " from (0, 0)";
  EXPECT_EQ(planner.lastPlanStats().simulations, po.num_simulations);
  const auto root = planner.rootActionStats();
  ASSERT_EQ(root.size(), 4u);
  EXPECT_EQ(root[kSouth].first, 0) << "an illegal move was simulated";
  EXPECT_EQ(root[kWest].first, 0) << "an illegal move was simulated";
  EXPECT_EQ(root[kNorth].first + root[kEast].first, po.num_simulations);
  EXPECT_GT(root[kNorth].first, 0);
  EXPECT_GT(root[kEast].first, 0);
}

TEST(SearchModel, BinaryObservationLikelihood) {
  World2D s(0.03, {}, "L", ObservationKind::kBinary);
  const GridSpec& g = s.shared.grid;
  SearchObservation seen;
  seen.kind = ObservationKind::kBinary;
  seen.target_seen = true;
  const SearchState near{s.find(Cell2{1, 1}, 0), g.index(Cell2{0, 0}), {}};
  const SearchState far{s.find(Cell2{10, 10}, 0), g.index(Cell2{0, 0}), {}};
  EXPECT_EQ(s.model->observationLogLikelihood(near, -1, seen), 0.0);
  EXPECT_NEAR(s.model->observationLogLikelihood(far, -1, seen), std::log(0.03 / 0.97), 1e-12);
  EXPECT_NE(s.model->observationKey(seen), 0u);
  // A grid observation is refused by a binary model, with the kinds named.
  SearchObservation grid;
  EXPECT_THROW(s.model->observationLogLikelihood(near, -1, grid), std::invalid_argument);
}

TEST(SearchModel, TheSummaryTellsTheSettleRuleWhatTheViewsDecidedAndContradicted) {
  World2D s(0.03);
  const GridSpec& g = s.shared.grid;
  Scene scene;
  scene.target = PlacedObject{"L", 0, Cell2{1, 2}};  // (1,2),(2,2),(1,3),(1,4)
  const int h = s.find(Cell2{1, 2}, 0);
  ASSERT_GE(h, 0);
  pomcp::Belief<SearchState> sure;
  sure.particles.push_back(SearchState{h, 0, {}});
  sure.weights.push_back(1.0);
  pomcp::Belief<SearchState> split = sure;
  split.particles.push_back(SearchState{s.find(Cell2{5, 5}, 0), 0, {}});
  split.weights = {0.5, 0.5};

  pomcp::BeliefSummary b = s.model->summarise(sure);
  EXPECT_TRUE(b.concentrated);
  EXPECT_FALSE(b.contradicted());
  EXPECT_EQ(b.known, 0);
  EXPECT_FALSE(s.model->summarise(split).concentrated);

  const SearchObservation truth = s.truthObservation(scene, g.index(Cell2{0, 0}));
  s.model->commit(-1, truth);
  b = s.model->summarise(sure);
  EXPECT_EQ(b.known, static_cast<int>(truth.cells.size()));
  EXPECT_FALSE(b.contradicted());
  EXPECT_EQ(b.top_key, s.poses[h].footprint.hash());

  // The same view with one of the L's cells reported empty: the cell, not confirmed, now
  // speaks against the footprint, however often it was seen as object.
  SearchObservation flipped = truth;
  const int cell = g.index(Cell2{1, 2});
  bool in_view = false;
  for (size_t i = 0; i < flipped.cells.size(); ++i)
    if (flipped.cells[i] == cell) {
      ASSERT_EQ(flipped.values[i], CellValue::kObject);
      flipped.values[i] = CellValue::kEmpty;
      in_view = true;
    }
  ASSERT_TRUE(in_view);
  s.model->commit(-1, truth);
  s.model->commit(-1, flipped);
  b = s.model->summarise(sure);
  EXPECT_TRUE(b.contradicted()) << "one empty report to two object reports";
  EXPECT_EQ(b.known, static_cast<int>(truth.cells.size())) << "nothing new was decided";
  EXPECT_FALSE(b.terminal);
  // Confirmed at last (terminal_confirmations object reports in a row): no longer waited for.
  for (int k = 0; k < s.options.terminal_confirmations; ++k) s.model->commit(-1, truth);
  EXPECT_FALSE(s.model->summarise(sure).contradicted());
}

// With objects of the target's colour about (error.same_colour_distractors), an I lying along
// the long side of a same-coloured L is part of the L: the L's foot beside it refutes it.
TEST(SearchModel, WithSameColouredObjectsTheCellsBesideAHypothesisRefuteIt) {
  Scene scene;
  scene.target = PlacedObject{"I", 0, Cell2{15, 15}};
  PlacedObject l{"L", 0, Cell2{1, 2}};  // (1,2) (2,2) (1,3) (1,4)
  l.colour = PlacedObject::kTargetColour;
  scene.distractors = {l};
  for (bool same : {false, true}) {
    SCOPED_TRACE(same ? "same-coloured objects" : "the paper's model");
    World2D s(0.03, {}, "I");
    s.shared.error.same_colour_distractors = same;
    s.model = std::make_unique<SearchModel>(s.shared, s.options, &s.poses, Cell2{0, 0});
    const GridSpec& g = s.shared.grid;
    const int inside = s.find(Cell2{1, 2}, 0), elsewhere = s.find(Cell2{10, 10}, 0);
    ASSERT_GE(inside, 0);
    ASSERT_GE(elsewhere, 0);
    s.model->setAgentCell(Cell2{1, 3});  // a view of the whole L
    const SearchObservation view = s.truthObservation(scene, g.index(Cell2{1, 3}));
    for (int k = 0; k < s.options.terminal_confirmations; ++k) s.model->commit(-1, view);
    const std::vector<double>& ll = s.model->hypothesisLogLikelihoods();
    pomcp::Belief<SearchState> sure;
    sure.particles.push_back(SearchState{inside, s.model->agentIndex(), {}});
    sure.weights.push_back(1.0);
    const pomcp::BeliefSummary b = s.model->summarise(sure);
    EXPECT_EQ(s.model->touchingTargetCells(inside), 1) << "the foot (2, 2), either way";
    EXPECT_EQ(s.model->touchingTargetCells(elsewhere), 0);
    if (same) {
      // The L's four cells cost the I elsewhere one flip a view, the foot beside the I inside
      // as much: no gain for the part of a larger object, and no end there.
      EXPECT_LE(ll[inside], ll[elsewhere] + 1e-9);
      EXPECT_FALSE(b.terminal);
      EXPECT_GT(b.disputed_cells, 0) << "nor may the settle rule end there";
    } else {
      // The paper's model: three of the four target cells explained beat none, and the I
      // inside the L is found.
      EXPECT_GT(ll[inside], ll[elsewhere]);
      EXPECT_TRUE(b.terminal);
    }
  }
}

// A cell whose predicted share lies on the threshold (search.share_margin): what a view
// reports there is no evidence either way, confirms nothing and contradicts nothing. Found on
// a tilted camera, where such cells occur (an upright letter, views around it).
TEST(SearchModel, ACellOnTheShareThresholdDecidesNothing) {
  const ObjectLibrary shipped =
      ObjectLibrary::loadFile(std::string(APE_SOURCE_DIR) + "/config/objects.yaml");
  SharedOptions shared;
  shared.camera.tilt_deg = 20.0;
  shared.camera.yaw_deg = 30.0;
  SearchOptions with, without;
  with.share_margin = 0.05;
  const PoseSpace poses(shipped.get("Z"), PlacementSet::kAny, shared.grid, {});
  const SearchModel on(shared, with, &poses, Cell2{0, 0}), off(shared, without, &poses, Cell2{0, 0});
  // The first (hypothesis, view) pair with a cell on the threshold that the view shows.
  int h = -1, view = -1, cell = -1;
  for (int i = 0; i < poses.size() && h < 0; i += 7)
    for (int a = 0; a < on.cameras().size() && h < 0; ++a) {
      const CellMask m = on.marginalCells(a, i) & on.footprint(a);
      if (m.any()) {
        m.forEach([&](int c) { cell = cell < 0 ? c : cell; });
        h = i, view = a;
      }
    }
  ASSERT_GE(h, 0) << "no cell on the threshold in any view";
  EXPECT_FALSE(off.marginalCells(view, h).any()) << "share_margin 0: every cell decides";
  // The noiseless report of that view for the hypothesis, and the same with the threshold
  // cell reported the other way.
  const CellMask shown = on.apparentCells(view, h);
  SearchObservation o;
  for (int c : on.footprintCells(view)) {
    o.cells.push_back(c);
    o.values.push_back(shown.test(c) ? CellValue::kObject : CellValue::kEmpty);
  }
  SearchObservation other = o;
  for (size_t i = 0; i < other.cells.size(); ++i)
    if (other.cells[i] == cell)
      other.values[i] = shown.test(cell) ? CellValue::kEmpty : CellValue::kObject;
  const SearchState s{h, view, {}, 0};
  EXPECT_DOUBLE_EQ(on.observationLogLikelihood(s, -1, other), on.observationLogLikelihood(s, -1, o));
  EXPECT_LT(off.observationLogLikelihood(s, -1, other), off.observationLogLikelihood(s, -1, o));
}

// The settle rule reads per-cell evidence: a grid search has it (search.settle_views), a
// binary one, which decides no cell, does not.
TEST(SearchEpisode, TheSettleRuleIsTheGridObservationsOnly) {
  World2D s;
  SearchOptions o = s.options;
  o.settle_views = 4;
  o.observation = ObservationKind::kGrid;
  const Shape& l = s.objects.get("L");
  EXPECT_EQ(SearchEpisode(s.shared, o, l, Cell2{0, 0}, {}, 1).episode().settleViews(), 4);
  o.observation = ObservationKind::kBinary;
  EXPECT_EQ(SearchEpisode(s.shared, o, l, Cell2{0, 0}, {}, 1).episode().settleViews(), 0);
}

}  // namespace
}  // namespace ape
