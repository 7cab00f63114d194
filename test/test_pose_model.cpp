// The 3D pose model: hand-off, occlusion and side views, soft equality, whole episodes.
#include <gtest/gtest.h>

#include <cstdio>

#include <algorithm>
#include <map>
#include <set>

#include "active_pose_estimation/config/configuration.h"
#include "active_pose_estimation/hierarchy/success.h"
#include "active_pose_estimation/pose/pose_episode.h"

namespace ape {
namespace {

const std::string kConfig = std::string(APE_SOURCE_DIR) + "/config";

struct Fixture {
  ObjectLibrary lib = ObjectLibrary::loadFile(kConfig + "/objects.yaml");
  Configuration config = loadConfigurationFile(kConfig + "/ape.yaml");
  SharedOptions shared = config.shared;
  PoseOptions pose = config.pose;
};

std::vector<Cell2> sorted(std::vector<Cell2> v) {
  std::sort(v.begin(), v.end(), [](Cell2 a, Cell2 b) { return a.y != b.y ? a.y < b.y : a.x < b.x; });
  return v;
}

TEST(HandOff, KeepsEveryConsistentPoseAndNoOther) {
  Fixture f;
  const PoseSpace3D poses(f.lib.get("L"), PlacementSet::kAny, f.shared.grid, {});
  BeliefHandOff h;
  h.object = "L";
  h.grid = f.shared.grid;
  h.map = Grid2D(20, 20);
  const PlacedObject flat{"L", 0, Cell2{4, 4}}, upright{"L", 4, Cell2{10, 2}};
  h.particles = {{0.5, flat}, {0.25, flat}, {0.25, upright}};
  const auto belief = handOffBelief(h, poses, 0);
  std::map<int, double> got;
  for (size_t i = 0; i < belief.particles.size(); ++i) got[belief.particles[i].hypothesis] += belief.weights[i];
  // By brute force: every pose whose footprint is one of the two footprints.
  const auto fp_flat = sorted(flat.footprint(f.lib)), fp_up = sorted(upright.footprint(f.lib));
  std::set<int> expected_flat, expected_up;
  for (int i = 0; i < poses.size(); ++i) {
    const auto fp = sorted(poses[i].pose.footprint(f.lib));
    if (fp == fp_flat) expected_flat.insert(i);
    if (fp == fp_up) expected_up.insert(i);
  }
  ASSERT_EQ(expected_flat.size(), 1u);  // an L's 4-cell footprint fixes the flat pose
  ASSERT_EQ(expected_up.size(), 2u);    // an upright L's 2-cell line: the foot either way
  std::set<int> keys;
  for (const auto& kv : got) keys.insert(kv.first);
  std::set<int> expected = expected_flat;
  expected.insert(expected_up.begin(), expected_up.end());
  EXPECT_EQ(keys, expected);
  EXPECT_NEAR(got[*expected_flat.begin()], 0.75, 1e-12);  // weights kept
  for (int i : expected_up) EXPECT_NEAR(got[i], 0.125, 1e-12);
  // A 2D particle of a pose the 3D space does not admit is dropped, not invented.
  const PoseSpace3D flat_only(f.lib.get("L"), PlacementSet::kFlat, f.shared.grid, {});
  BeliefHandOff only_up = h;
  only_up.particles = {{1.0, upright}};
  EXPECT_THROW(handOffBelief(only_up, flat_only, 0), std::runtime_error);
}

TEST(PoseModel, UprightTHiddenCellsNeedASideView) {
  Fixture f;
  // An upright T along x at (9, 10): the bar at level 2 over x 9..11, the stem at x = 10,
  // levels 0 and 1, hidden under the bar's middle cube from straight above.
  Scene scene;
  scene.target = PlacedObject{"T", 4, Cell2{9, 10}};
  const Cell2 above{10, 10};
  PoseGridWorld world(scene, f.lib, f.shared, above, 1);
  SharedOptions noiseless = f.shared;
  noiseless.error.cell_flip_probability = 0.0;
  PoseGridWorld exact(scene, f.lib, noiseless, above, 1);
  const GridSpec& g = f.shared.grid;
  const int stem0 = g.index(Cell3{10, 10, 0}), stem1 = g.index(Cell3{10, 10, 1});
  auto sees = [&](const PoseObservation& o, int v) {
    return std::find(o.voxels.begin(), o.voxels.end(), v) != o.voxels.end();
  };
  const PoseObservation top = exact.observe();
  EXPECT_FALSE(sees(top, stem0));
  EXPECT_FALSE(sees(top, stem1));
  EXPECT_TRUE(sees(top, g.index(Cell3{10, 10, 2})));  // the bar's top
  // Two cells to the side (south), the stem's -y face is seen.
  std::string err;
  ASSERT_TRUE(exact.move(kSouth, &err));
  ASSERT_TRUE(exact.move(kSouth, &err));
  const PoseObservation side = exact.observe();
  EXPECT_TRUE(sees(side, stem0));
  EXPECT_TRUE(sees(side, stem1));

  // The episode from above ends only after such a view, with the right pose.
  BeliefHandOff h;
  h.object = "T";
  h.grid = g;
  h.map = Grid2D(20, 20);
  h.particles = {{1.0, scene.target}};
  int side_views = 0;
  const PoseResult r =
      runPoseEpisode(f.shared, f.pose, f.lib, scene, &world, h, PosePrior::kHandOff, 3,
                     [&](const pomcp::StepRecord& s) { side_views += s.agent.y != 10; });
  EXPECT_TRUE(poseSucceeded(r));
  EXPECT_GE(r.steps, 1);
  EXPECT_GE(side_views, 1);
}

TEST(PoseModel, SoftEqualityComparesCoreVoxelsOnly) {
  Fixture f;
  const PoseSpace3D poses(f.lib.get("L"), PlacementSet::kAny, f.shared.grid, {});
  PoseModel model(f.shared, f.pose, &poses, Cell2{5, 5});
  PoseObservation a, b, c;
  const GridSpec& g = f.shared.grid;
  a.voxels = {g.index(Cell3{5, 5, 0}), g.index(Cell3{6, 5, 0}), g.index(Cell3{5, 6, 0})};
  a.values = {CellValue::kObject, CellValue::kEmpty, CellValue::kEmpty};
  b = a;  // the same core voxel, other empty voxels seen (noise in the rest of the cloud)
  b.voxels.push_back(g.index(Cell3{7, 7, 0}));
  b.values.push_back(CellValue::kEmpty);
  b.values[1] = CellValue::kOtherObject;
  c = a;  // another core voxel
  c.values[2] = CellValue::kObject;
  EXPECT_EQ(model.observationKey(a), model.observationKey(b));
  EXPECT_NE(model.observationKey(a), model.observationKey(c));
  // Bad input: a voxel off the grid is refused with a clear error.
  PoseObservation bad = a;
  bad.voxels[0] = g.numVoxels() + 3;
  EXPECT_THROW(model.commit(-1, bad), std::invalid_argument);
}

TEST(PoseModel, EstimatesEveryShippedLetterFlatAndUpright) {
  Fixture f;
  for (const auto& name : f.lib.names()) {
    for (int orientation : {1, 5}) {  // flat and upright, a quarter turn
      Scene scene;
      scene.target = PlacedObject{name, orientation, Cell2{8, 9}};
      ASSERT_NO_THROW(scene.validate(f.lib));
      // The search's belief as it would hand it over: every footprint-consistent pose.
      BeliefHandOff h;
      h.object = name;
      h.grid = f.shared.grid;
      h.map = Grid2D(20, 20);
      h.particles = {{1.0, scene.target}};
      PoseGridWorld world(scene, f.lib, f.shared, Cell2{9, 8}, 11);
      const PoseResult r =
          runPoseEpisode(f.shared, f.pose, f.lib, scene, &world, h, PosePrior::kHandOff, 7);
      EXPECT_TRUE(poseSucceeded(r)) << name << " orientation " << orientation << " steps " << r.steps;
      EXPECT_EQ(r.estimated_voxels, r.true_voxels) << name;
    }
  }
}

TEST(PoseModel, HandOffNeedsFewerStepsThanAUniformPrior) {
  // Over 8 seeds (planner and noise) and two letters, not one seed: the hand-off's prior must
  // save steps in total, in at least half of the 16 pairs, and succeed in at least 12 of 16.
  // Measured: 365 steps against 414, fewer in 11 pairs, 14 successes (seed 1 spends the
  // whole budget for both letters).
  Fixture f;
  int handoff_steps = 0, uniform_steps = 0, pairs = 0, fewer = 0, successes = 0;
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    for (const auto& name : {"L", "Z"}) {
      Scene scene;
      scene.target = PlacedObject{name, 4, Cell2{6, 6}};  // upright: the foot's side is unknown
      BeliefHandOff h;
      h.object = name;
      h.grid = f.shared.grid;
      h.map = Grid2D(20, 20);
      h.particles = {{1.0, scene.target}};
      PoseGridWorld w1(scene, f.lib, f.shared, Cell2{12, 12}, seed + 3),
          w2(scene, f.lib, f.shared, Cell2{12, 12}, seed + 3);
      const auto a =
          runPoseEpisode(f.shared, f.pose, f.lib, scene, &w1, h, PosePrior::kHandOff, seed);
      const auto b =
          runPoseEpisode(f.shared, f.pose, f.lib, scene, &w2, h, PosePrior::kUniform, seed);
      successes += poseSucceeded(a);
      const int ua = a.steps, ub = poseSucceeded(b) ? b.steps : f.pose.max_steps;
      std::printf("[ measured ] %s seed %llu: hand-off %d steps, uniform %d\n", name,
                  static_cast<unsigned long long>(seed), ua, ub);
      handoff_steps += ua;
      uniform_steps += ub;
      ++pairs;
      fewer += ua < ub;
    }
  }
  EXPECT_LT(handoff_steps, uniform_steps);
  EXPECT_GE(2 * fewer, pairs) << fewer << " of " << pairs;
  EXPECT_GE(successes, 12) << successes << " of " << pairs;
}

TEST(PoseSpace, PlacementsWithTheSameVoxelsAreOneHypothesis) {
  // An O turned by 180 deg, or an upright I turned by 90, occupies the same cubes: one pose
  // per set of voxels, in the 2D and the 3D pose spaces, and a duplicate orientation handed
  // over by the search finds the one that stands for it.
  Fixture f;
  const GridSpec& g = f.shared.grid;
  for (const auto& name : f.lib.names()) {
    const Shape& shape = f.lib.get(name);
    const PoseSpace3D poses(shape, PlacementSet::kAny, g, {});
    std::set<std::vector<int>> distinct;
    for (int o = 0; o < Shape::kNumOrientations; ++o)
      for (int y = 0; y < g.height; ++y)
        for (int x = 0; x < g.width; ++x) {
          std::vector<int> v;
          bool fits = true;
          for (const Cell3& c : shape.orientation(o).cells) {
            const Cell3 w{x + c.x, y + c.y, c.z};
            fits = fits && g.contains(w);
            if (fits) v.push_back(g.index(w));
          }
          if (!fits) continue;
          std::sort(v.begin(), v.end());
          distinct.insert(v);
        }
    EXPECT_EQ(poses.size(), static_cast<int>(distinct.size())) << name;
    EXPECT_EQ(PoseSpace(shape, PlacementSet::kAny, g, {}).size(), poses.size()) << name;
  }
  const Shape& o = f.lib.get("O");
  EXPECT_EQ(o.distinctOrientations(PlacementSet::kFlat), (std::vector<int>{0}));
  EXPECT_EQ(o.distinctOrientations(PlacementSet::kUpright), (std::vector<int>{4, 5}));
  const PoseSpace3D poses(o, PlacementSet::kAny, g, {});
  const int canonical = poses.find(PlacedObject{"O", 0, Cell2{3, 3}});
  ASSERT_GE(canonical, 0);
  EXPECT_EQ(poses.find(PlacedObject{"O", 2, Cell2{3, 3}}), canonical);
  EXPECT_EQ(poses.find(PlacedObject{"O", 6, Cell2{3, 3}}),
            poses.find(PlacedObject{"O", 4, Cell2{3, 3}}));
}

TEST(PoseModel, VoxelsNoViewCanShowDoNotHoldThePhaseUp) {
  // An upright I (three cubes in one column) between four obstacle columns as tall as the
  // voxel levels: only its top cube can be seen, from above. The terminal rule asks for the
  // observable voxels only, so the phase ends on it, by that rule, with the right pose.
  Fixture f;
  const GridSpec& g = f.shared.grid;
  Scene scene;
  scene.target = PlacedObject{"I", 4, Cell2{10, 10}};
  scene.obstacles = {Cell2{9, 10}, Cell2{11, 10}, Cell2{10, 9}, Cell2{10, 11}};
  ASSERT_NO_THROW(scene.validate(f.lib));
  BeliefHandOff h;
  h.object = "I";
  h.grid = g;
  h.map = Grid2D(g.width, g.height, CellValue::kEmpty);  // as a finished search leaves it
  h.map.at(scene.target.anchor) = CellValue::kObject;
  for (const Cell2& c : scene.obstacles) h.map.at(c) = CellValue::kBlocked;
  h.particles = {{1.0, scene.target}};
  const PoseSpace3D poses(f.lib.get("I"), f.pose.placement, g, scene.obstacles);
  const PoseModel model(f.shared, f.pose, &poses, Cell2{10, 12}, h.map);
  const int i = poses.find(scene.target);
  ASSERT_GE(i, 0);
  VoxelMask top;
  top.set(g.index(Cell3{10, 10, 2}));
  EXPECT_EQ(model.observable(i), top);
  // In the open the whole column is observable.
  const PoseSpace3D open(f.lib.get("I"), f.pose.placement, g, {});
  const PoseModel open_model(f.shared, f.pose, &open, Cell2{10, 12},
                             Grid2D(g.width, g.height));
  EXPECT_EQ(open_model.observable(open.find(scene.target)), open[open.find(scene.target)].voxels);

  PoseGridWorld world(scene, f.lib, f.shared, Cell2{10, 12}, 3);
  const PoseResult r =
      runPoseEpisode(f.shared, f.pose, f.lib, scene, &world, h, PosePrior::kHandOff, 5);
  EXPECT_EQ(r.stop, pomcp::StopReason::kTerminal) << "steps " << r.steps;
  EXPECT_TRUE(poseSucceeded(r));
  EXPECT_LT(r.steps, f.pose.max_steps);
}

TEST(PoseModel, TheSummaryTellsTheSettleRuleWhatTheViewsDecidedAndContradicted) {
  // An upright I (three cubes in one column) in the open; the belief all on it.
  Fixture f;
  const GridSpec& g = f.shared.grid;
  const PlacedObject truth{"I", 4, Cell2{10, 10}};
  const PoseSpace3D poses(f.lib.get("I"), f.pose.placement, g, {});
  PoseModel model(f.shared, f.pose, &poses, Cell2{10, 12}, Grid2D(g.width, g.height));
  const int h = poses.find(truth);
  ASSERT_GE(h, 0);
  pomcp::Belief<PoseState> sure;
  PoseState st;
  st.hypothesis = h;
  st.agent = g.index(Cell2{10, 12});
  sure.particles.push_back(st);
  sure.weights.push_back(1.0);

  pomcp::BeliefSummary b = model.summarise(sure);
  EXPECT_TRUE(b.concentrated);
  EXPECT_FALSE(b.contradicted());
  EXPECT_EQ(b.known, 0);

  const int top = g.index(Cell3{10, 10, 2}), middle = g.index(Cell3{10, 10, 1});
  PoseObservation o;
  o.voxels = {top, middle};
  o.values = {CellValue::kObject, CellValue::kEmpty};  // the middle cube seen through
  model.commit(-1, o);
  b = model.summarise(sure);
  EXPECT_EQ(b.known, 2);
  EXPECT_TRUE(b.contradicted()) << "the middle voxel was seen through";
  EXPECT_FALSE(b.terminal);

  o.values = {CellValue::kObject, CellValue::kObject};
  model.commit(-1, o);
  model.commit(-1, o);  // two object reports in a row: confirmed, no longer waited for
  b = model.summarise(sure);
  EXPECT_FALSE(b.contradicted());
  EXPECT_EQ(b.known, 2);
}

}  // namespace
}  // namespace ape
