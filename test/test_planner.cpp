// The planner on whole episodes: it finds each shipped letter, its belief concentrates on the
// truth, and the same seed gives the same episode.
#include <gtest/gtest.h>

#include "active_pose_estimation/config/configuration.h"
#include "active_pose_estimation/search/grid_world.h"
#include "active_pose_estimation/search/search_episode.h"

namespace ape {
namespace {

const std::string kConfig = std::string(APE_SOURCE_DIR) + "/config";

struct Trace {
  std::vector<int> actions;
  std::vector<double> top_share;
  int reused = 0;
};

SearchResult run(const SearchOptions& o, const ObjectLibrary& lib, const Scene& scene,
                 uint64_t seed, Trace* trace = nullptr) {
  GridWorld world(scene, lib, o, seed + 100);
  return runSearchEpisode(o, lib, scene, &world, seed, [&](const pomcp::StepRecord& r) {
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
    EXPECT_TRUE(r.terminal) << name << " not found in " << r.steps << " steps";
    EXPECT_TRUE(r.success) << name;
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
  spec.grid = o.grid;
  spec.object = "I";
  spec.placement = PlacementSet::kUpright;
  int found = 0, n = 200;
  for (int e = 0; e < n; ++e) {
    const Scene scene = randomScene(spec, lib, Rng::derive(7, e));
    found += run(o, lib, scene, Rng::derive(8, e)).success;
  }
  EXPECT_GE(found, 0.96 * n) << found << " of " << n;
}

TEST(Planner, FindsTheTargetAmongDistractorsAndObstacles) {
  const auto lib = ObjectLibrary::loadFile(kConfig + "/objects.yaml");
  const SearchOptions o = loadConfigurationFile(kConfig + "/ape.yaml").search;
  const Scene scene = loadSceneFile(kConfig + "/scenes/distractors.yaml", lib);
  const SearchResult r = run(o, lib, scene, 3);
  EXPECT_TRUE(r.success) << "steps " << r.steps;
}

TEST(Planner, BinaryObservationsConcentrateTheBeliefAroundTheObject) {
  // One bit per image says little about which cells are the object, but the belief must
  // still move onto the object: after the budget, most of it overlaps the true footprint.
  const auto lib = ObjectLibrary::loadFile(kConfig + "/objects.yaml");
  SearchOptions o = loadConfigurationFile(kConfig + "/ape.yaml").search;
  o.observation = ObservationKind::kBinary;
  Scene scene;
  scene.target = PlacedObject{"L", 0, Cell2{9, 8}};
  const PoseSpace poses(lib.get("L"), o.placement, o.grid, {});
  SearchModel model(o, &poses, Cell2{0, 0});
  SearchPlanner planner(&model, o.planner);
  planner.initialiseBelief();
  GridWorld world(scene, lib, o, 4);
  CellMask truth;
  for (const Cell2& c : scene.target.footprint(lib)) truth.set(o.grid.index(c));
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

TEST(Planner, TreeReuseAndTimeBudget) {
  const auto lib = ObjectLibrary::loadFile(kConfig + "/objects.yaml");
  SearchOptions o = loadConfigurationFile(kConfig + "/ape.yaml").search;
  Scene scene;
  scene.target = PlacedObject{"I", 0, Cell2{8, 8}};
  const PoseSpace poses(lib.get("I"), o.placement, o.grid, {});
  SearchModel model(o, &poses, Cell2{0, 0});
  o.planner.time_budget_ms = 2.0;
  SearchPlanner planner(&model, o.planner);
  planner.initialiseBelief();
  GridWorld world(scene, lib, o, 1);
  planner.update(-1, world.observe());
  int reused = 0;
  for (int i = 0; i < 5; ++i) {
    const int a = planner.plan();
    EXPECT_GT(planner.lastPlanStats().simulations, 10);
    EXPECT_GE(planner.lastPlanStats().elapsed_ms, 2.0);
    std::string err;
    ASSERT_TRUE(world.move(a, &err)) << err;
    reused += planner.update(a, world.observe()).tree_reused;
  }
  EXPECT_GT(reused, 0) << "an empty view is predicted by most particles: its subtree exists";
}

}  // namespace
}  // namespace ape
