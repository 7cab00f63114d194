// The planner on whole episodes: it finds each shipped letter, its belief concentrates on the
// truth, the same seed gives the same episode, a decoy of flipped cells does not end it, and
// the time budget drives planning.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <optional>

#include "active_pose_estimation/config/configuration.h"
#include "active_pose_estimation/hierarchy/success.h"
#include "active_pose_estimation/search/grid_world.h"
#include "active_pose_estimation/search/search_episode.h"

namespace ape {
namespace {

const std::string kConfig = std::string(APE_SOURCE_DIR) + "/config";

// The shipped configuration's shared section, read once (the models keep a reference).
const SharedOptions& shared() {
  static const SharedOptions s = loadConfigurationFile(kConfig + "/ape.yaml").shared;
  return s;
}

struct Trace {
  std::vector<int> actions;
  std::vector<double> top_share;
  int reused = 0;
};

SearchResult run(const SearchOptions& o, const ObjectLibrary& lib, const Scene& scene,
                 uint64_t seed, Trace* trace = nullptr, SearchWorld* custom = nullptr) {
  std::optional<GridWorld> own;  // the episode's world unless the test brings its own
  SearchWorld* world =
      custom ? custom : &own.emplace(scene, lib, shared(), o.observation, seed + 100);
  return runSearchEpisode(shared(), o, lib, scene, world, seed,
                          [&](const pomcp::StepRecord& r) {
    if (!trace) return;
    trace->actions.push_back(r.action);
    trace->top_share.push_back(r.belief.top_share);
  });
}

TEST(Planner, FindsEveryShippedLetterInAFixedScene) {
  const auto lib = ObjectLibrary::loadFile(kConfig + "/objects.yaml");
  const SearchOptions o = loadConfigurationFile(kConfig + "/ape.yaml").search;
  for (const auto& name : lib.names()) {
    // The same fixed pose for every letter: anchor (11, 9), a quarter turn, out of the first view.
    Scene scene;
    scene.target = PlacedObject{name, 1, Cell2{11, 9}};
    ASSERT_NO_THROW(scene.validate(lib)) << name;
    Trace t;
    const SearchResult r = run(o, lib, scene, 5, &t);
    EXPECT_TRUE(r.concluded()) << name << " not found in " << r.steps << " steps";
    EXPECT_TRUE(searchSucceeded(r)) << name;
    EXPECT_EQ(r.estimate, r.truth) << name;
    // The belief concentrated: at the end one footprint (the true one) holds >= 90 %.
    ASSERT_FALSE(t.top_share.empty());
    EXPECT_GE(t.top_share.back(), 0.9) << name;
    EXPECT_LT(t.top_share.front(), 0.2) << name << ": the first view should leave the pose open";
    EXPECT_LE(r.steps, o.max_steps);
  }
}

TEST(Planner, CoversTheGridWellEnoughToFindAnUprightIAnywhere) {
  // An upright I casts one cell, so it hides in any strip the search leaves unobserved: the
  // hardest target for coverage. 200 random placements (fixed seeds): the shipped planner
  // must find at least 96 % within the budget. Without the coverage shaping and rollouts
  // (frontier 0, towards_hypothesis rollouts, c 10, 2 confirmations) it found 185 of these;
  // with them, 200.
  const auto lib = ObjectLibrary::loadFile(kConfig + "/objects.yaml");
  SearchOptions o = loadConfigurationFile(kConfig + "/ape.yaml").search;
  o.placement = PlacementSet::kUpright;
  RandomSceneSpec spec;
  spec.grid = shared().grid;
  spec.object = "I";
  spec.placement = PlacementSet::kUpright;
  int found = 0, n = 200;
  for (int e = 0; e < n; ++e) {
    const Scene scene = randomScene(spec, lib, Rng::derive(7, e));
    found += searchSucceeded(run(o, lib, scene, Rng::derive(8, e)));
  }
  EXPECT_GE(found, 0.96 * n) << found << " of " << n;
}

TEST(Planner, FindsTheTargetAmongDistractorsAndObstacles) {
  const auto lib = ObjectLibrary::loadFile(kConfig + "/objects.yaml");
  const SearchOptions o = loadConfigurationFile(kConfig + "/ape.yaml").search;
  const Scene scene = loadSceneFile(kConfig + "/scenes/distractors.yaml", lib);
  const SearchResult r = run(o, lib, scene, 3);
  EXPECT_TRUE(searchSucceeded(r)) << "steps " << r.steps;
}

TEST(Planner, BinaryObservationsConcentrateTheBeliefAroundTheObject) {
  // One bit per image says little about which cells are the object, but the belief must
  // still move onto the object: after the budget, most of it overlaps the true footprint.
  const auto lib = ObjectLibrary::loadFile(kConfig + "/objects.yaml");
  SearchOptions o = loadConfigurationFile(kConfig + "/ape.yaml").search;
  o.observation = ObservationKind::kBinary;
  Scene scene;
  scene.target = PlacedObject{"L", 0, Cell2{9, 8}};
  const PoseSpace poses(lib.get("L"), o.placement, shared().grid, {});
  SearchModel model(shared(), o, &poses, Cell2{0, 0});
  SearchPlanner planner(&model, o.planner);
  planner.initialiseBelief();
  GridWorld world(scene, lib, shared(), o.observation, 4);
  CellMask truth;
  for (const Cell2& c : scene.target.footprint(lib)) truth.set(shared().grid.index(c));
  auto overlap = [&] {
    double w = 0;
    for (size_t i = 0; i < planner.belief().particles.size(); ++i)
      if (poses[planner.belief().particles[i].hypothesis].footprint.intersects(truth))
        w += planner.belief().weights[i];
    return w;
  };
  planner.update(-1, world.observe());
  const double prior = overlap();
  for (int step = 0; step < 60; ++step) {
    const int a = planner.plan();
    ASSERT_TRUE(world.move(a, nullptr));
    planner.update(a, world.observe());
  }
  EXPECT_LT(prior, 0.1);
  EXPECT_GT(overlap(), 0.5);
}

TEST(Planner, SameSeedSameEpisode) {
  const auto lib = ObjectLibrary::loadFile(kConfig + "/objects.yaml");
  const SearchOptions o = loadConfigurationFile(kConfig + "/ape.yaml").search;
  Scene scene;
  scene.target = PlacedObject{"T", 2, Cell2{12, 4}};
  Trace a, b, c;
  const auto ra = run(o, lib, scene, 42, &a);
  const auto rb = run(o, lib, scene, 42, &b);
  run(o, lib, scene, 43, &c);
  EXPECT_EQ(a.actions, b.actions);
  EXPECT_EQ(a.top_share, b.top_share);
  EXPECT_EQ(ra.steps, rb.steps);
  EXPECT_NE(a.actions, c.actions) << "another seed should give another episode";
}

// The camera's reports with a decoy: every cell of a wrong footprint that comes into view is
// reported object -- but, when `break_runs` is set, every third report of each such cell is
// the truth (empty), so that no decoy cell is reported object terminal_confirmations (3) times
// in a row; `hide_truth` also reports the true target's cells empty.
class DecoyWorld : public SearchWorld {
 public:
  DecoyWorld(GridWorld* inner, const GridSpec& grid, const std::vector<Cell2>& decoy,
             const std::vector<Cell2>& truth, bool break_runs, bool hide_truth)
      : inner_(inner), break_runs_(break_runs) {
    for (const Cell2& c : decoy) decoy_[grid.index(c)] = 0;
    if (hide_truth)
      for (const Cell2& c : truth) hidden_.push_back(grid.index(c));
  }
  Cell2 agentCell() const override { return inner_->agentCell(); }
  bool move(int action, std::string* error) override { return inner_->move(action, error); }
  SearchObservation observe() override {
    SearchObservation o = inner_->observe();
    for (size_t i = 0; i < o.cells.size(); ++i) {
      if (std::count(hidden_.begin(), hidden_.end(), o.cells[i])) o.values[i] = CellValue::kEmpty;
      const auto it = decoy_.find(o.cells[i]);
      if (it == decoy_.end()) continue;
      const int n = it->second++;
      if (!break_runs_ || n % 3 != 2) o.values[i] = CellValue::kObject;
    }
    return o;
  }

 private:
  GridWorld* inner_;
  bool break_runs_;
  std::map<int, int> decoy_;  // cell -> reports so far
  std::vector<int> hidden_;
};

std::vector<Cell2> sortedCells(std::vector<Cell2> v) {
  std::sort(v.begin(), v.end(),
            [](const Cell2& a, const Cell2& b) { return a.y != b.y ? a.y < b.y : a.x < b.x; });
  return v;
}

bool endedOn(const SearchResult& r, const std::vector<Cell2>& sorted_cells) {
  return r.concluded() && sortedCells(r.estimate) == sorted_cells;
}

TEST(Planner, FlippedCellsThatMakeAWrongFootprintLookCompleteDoNotEndTheSearch) {
  const auto lib = ObjectLibrary::loadFile(kConfig + "/objects.yaml");
  SearchOptions o = loadConfigurationFile(kConfig + "/ape.yaml").search;
  o.max_steps = 60;
  Scene scene;
  scene.target = PlacedObject{"L", 0, Cell2{4, 12}};
  const PlacedObject decoy{"L", 0, Cell2{12, 5}};
  const std::vector<Cell2> decoy_cells = sortedCells(decoy.footprint(lib));
  const std::vector<Cell2> truth_cells = sortedCells(scene.target.footprint(lib));
  int on_decoy_control = 0, on_decoy = 0, on_truth = 0;
  for (uint64_t seed : {1, 2, 3}) {
    // Control: a decoy reported object every time, the truth hidden -- the decoy is, to the
    // camera, the target, and the search ends on it. This shows the stream is a real threat.
    {
      GridWorld inner(scene, lib, shared(), o.observation, seed + 50);
      DecoyWorld world(&inner, shared().grid, decoy_cells, truth_cells, false, true);
      const SearchResult r = run(o, lib, scene, seed, nullptr, &world);
      on_decoy_control += endedOn(r, decoy_cells);
    }
    // The same decoy with every third report true: never confirmed, never the end.
    GridWorld inner(scene, lib, shared(), o.observation, seed + 50);
    DecoyWorld world(&inner, shared().grid, decoy_cells, truth_cells, true, false);
    const SearchResult r = run(o, lib, scene, seed, nullptr, &world);
    EXPECT_FALSE(endedOn(r, decoy_cells))
        << "seed " << seed << ": ended on the decoy after " << r.steps << " steps";
    on_decoy += endedOn(r, decoy_cells);
    on_truth += searchSucceeded(r);
  }
  std::printf("[ measured ] decoy: control ended on it %d of 3; with broken runs %d of 3 on it, "
              "%d of 3 found the target\n", on_decoy_control, on_decoy, on_truth);
  EXPECT_GE(on_decoy_control, 2) << "the control decoy does not look like the target";
}

TEST(Planner, TreeReuseAndTimeBudget) {
  // No timing assert: with num_simulations 1, a planner that obeys its time budget runs many
  // simulations (a budget ignored, or read as a count, gives 1), and the same planner without
  // a budget runs exactly num_simulations.
  const auto lib = ObjectLibrary::loadFile(kConfig + "/objects.yaml");
  SearchOptions o = loadConfigurationFile(kConfig + "/ape.yaml").search;
  Scene scene;
  scene.target = PlacedObject{"I", 0, Cell2{8, 8}};
  const PoseSpace poses(lib.get("I"), o.placement, shared().grid, {});
  SearchModel model(shared(), o, &poses, Cell2{0, 0});
  o.planner.num_simulations = 1;
  o.planner.time_budget_ms = 2.0;
  SearchPlanner planner(&model, o.planner);
  planner.initialiseBelief();
  GridWorld world(scene, lib, shared(), o.observation, 1);
  planner.update(-1, world.observe());
  int reused = 0;
  for (int i = 0; i < 5; ++i) {
    const int a = planner.plan();
    EXPECT_GT(planner.lastPlanStats().simulations, 1) << "the time budget did not drive the plan";
    // The contract: planning stops once the budget is spent, never before it.
    EXPECT_GE(planner.lastPlanStats().elapsed_ms, o.planner.time_budget_ms);
    std::string err;
    ASSERT_TRUE(world.move(a, &err)) << err;
    reused += planner.update(a, world.observe()).tree_reused;
  }
  EXPECT_GT(reused, 0) << "an empty view is predicted by most particles: its subtree exists";

  o.planner.time_budget_ms = 0.0;
  o.planner.num_simulations = 7;
  SearchPlanner counted(&model, o.planner);
  counted.initialiseBelief();
  GridWorld world2(scene, lib, shared(), o.observation, 1);
  counted.update(-1, world2.observe());
  for (int i = 0; i < 3; ++i) {
    counted.plan();
    EXPECT_EQ(counted.lastPlanStats().simulations, 7);
  }
}

}  // namespace
}  // namespace ape
