// The search's baseline policies (search/baseline_policies.h): the sweep's route covers the
// grid from the nearest corner, both baselines find letters they have never seen on the same
// belief and terminal rule as the planner, a target in the first view is confirmed at once,
// the greedy gain is information only a legal move can bring, the same seed gives the same
// episode, and a policy that returns an illegal move ends the episode in a defined state.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <set>
#include <string>
#include <tuple>

#include "active_pose_estimation/config/configuration.h"
#include "active_pose_estimation/hierarchy/success.h"
#include "active_pose_estimation/search/baseline_policies.h"
#include "active_pose_estimation/search/grid_world.h"
#include "active_pose_estimation/search/search_episode.h"

namespace ape {
namespace {

const std::string kConfig = std::string(APE_SOURCE_DIR) + "/config";
const std::string kTallLetters = std::string(APE_SOURCE_DIR) + "/test/data/tall_letters.yaml";

const Configuration& reference() {
  static const Configuration c = loadConfigurationFile(kConfig + "/ape.yaml");
  return c;
}

// A 13 x 9 grid of 3 cm cells: not the reference's shape, nor square.
const SharedOptions& oddGrid() {
  static const SharedOptions s = [] {
    SharedOptions o = reference().shared;
    o.grid.width = 13;
    o.grid.height = 9;
    o.grid.cell_size_m = 0.03;
    o.validate();
    return o;
  }();
  return s;
}

// The reference camera tilted 20 deg towards +y: it sees the table's two near rows only from
// beyond the table (the camera cells y = -2 and -1).
const SharedOptions& tilted() {
  static const SharedOptions s = [] {
    SharedOptions o = reference().shared;
    o.camera.tilt_deg = 20.0;
    o.validate();
    return o;
  }();
  return s;
}

SearchOptions withPolicy(SearchPolicy p) {
  SearchOptions o = reference().search;
  o.policy = p;
  return o;
}

// The cells a walk from `from` through the route's ends (moveTowards' way: the longer axis
// first, which on a free grid is a straight strip) lets the camera see.
std::set<int> routeCoverage(const SearchModel& m, Cell2 from, const std::vector<Cell2>& route) {
  std::set<int> seen;
  auto look = [&](Cell2 c) {
    for (int k : m.footprintCells(m.cameras().index(c))) seen.insert(k);
  };
  Cell2 at = from;
  look(at);
  for (const Cell2 end : route) {
    while (at != end) {
      if (at.x != end.x) at.x += end.x > at.x ? 1 : -1;
      else at.y += end.y > at.y ? 1 : -1;
      look(at);
    }
  }
  return seen;
}

bool fits(const PlacedObject& p, const ObjectLibrary& lib, const GridSpec& g) {
  for (const Cell2 c : p.footprint(lib))
    if (!g.contains(c)) return false;
  return true;
}

TEST(SweepPolicy, TheRouteStartsAtTheNearestCornerAndCoversEveryCell) {
  const ObjectLibrary lib = ObjectLibrary::loadFile(kTallLetters);
  for (const SharedOptions* shared : {&reference().shared, &oddGrid(), &tilted()}) {
    const GridSpec& g = shared->grid;
    for (const Cell2 start : {Cell2{0, 0}, Cell2{g.width - 1, g.height - 1}, Cell2{g.width / 2, 1},
                              Cell2{1, g.height - 2}}) {
      const SearchEpisode e(*shared, withPolicy(SearchPolicy::kSweep), lib.get("F"), start, {}, 1);
      const SweepPolicy sweep(e.model());
      const std::vector<Cell2>& route = sweep.route();
      const std::string where = std::to_string(g.width) + " x " + std::to_string(g.height) +
                                " from (" + std::to_string(start.x) + ", " +
                                std::to_string(start.y) + ")";
      ASSERT_GE(route.size(), 2u) << where;
      // The first strip begins in the start's quadrant: its corner is the nearest.
      EXPECT_EQ(route[0].x < g.width / 2.0, start.x < g.width / 2.0) << where;
      EXPECT_EQ(route[0].y < g.height / 2.0, start.y < g.height / 2.0) << where;
      for (const Cell2 c : route) EXPECT_TRUE(e.model().cameras().contains(c)) << where;
      if (shared == &tilted()) {  // the near rows need the cells beyond the table
        EXPECT_TRUE(std::any_of(route.begin(), route.end(), [](Cell2 c) { return c.y < 0; }))
            << where;
      }
      EXPECT_EQ(static_cast<int>(routeCoverage(e.model(), start, route).size()), g.numCells())
          << where << ": a cell no strip shows";
    }
  }
}

// Letters the package does not ship, at poses out of the first view, on two grids.
TEST(BaselinePolicies, FindUnseenLettersOnTheSameBeliefAndTerminalRule) {
  const ObjectLibrary lib = ObjectLibrary::loadFile(kTallLetters);
  for (const SearchPolicy p :
       {SearchPolicy::kSweep, SearchPolicy::kGreedy, SearchPolicy::kOracle}) {
    for (const SharedOptions* shared : {&reference().shared, &oddGrid(), &tilted()}) {
      const SearchOptions o = withPolicy(p);
      int found = 0, episodes = 0;
      for (const std::string& name : lib.names()) {
        for (int orientation : {0, 3, 6}) {
          Scene scene;
          scene.grid = shared->grid;
          // The tilted camera's letter on the table's near edge: seen only from beyond it.
          scene.target = PlacedObject{name, orientation,
                                      Cell2{shared->grid.width - 6, shared == &tilted() ? 0 : 3}};
          scene.agent_start = Cell2{0, shared->grid.height - 1};
          if (!fits(scene.target, lib, scene.grid)) continue;
          ASSERT_NO_THROW(scene.validate(lib));
          const uint64_t seed = 7 + orientation;
          GridWorld world(scene, lib, *shared, o.observation, seed + 100);
          int simulations = 0;
          const SearchResult r = runSearchEpisode(
              *shared, o, lib, scene, &world, seed,
              [&](const pomcp::StepRecord& step) { simulations += step.simulations; });
          ++episodes;
          found += searchSucceeded(r);
          // On the tilted camera's near edge an upright letter's overhung cells may never be
          // confirmed (the budget ends it with the belief on it, doc/results.md (ix)): there
          // the count below decides.
          if (shared != &tilted())
            EXPECT_TRUE(searchSucceeded(r))
                << toString(p) << " " << name << " orientation " << orientation << " on "
                << shared->grid.width << " x " << shared->grid.height << ": stop "
                << pomcp::toString(r.stop) << " after " << r.steps << " steps";
          else if (!searchSucceeded(r))
            EXPECT_EQ(r.stop, pomcp::StopReason::kBudget) << "never a wrong footprint";
          if (r.concluded()) {
            EXPECT_GE(r.final_top_share, o.terminal_belief_share);
          }
          EXPECT_EQ(simulations, 0) << "a baseline plans nothing";
        }
      }
      EXPECT_GE(episodes, 10);
      // Tilted, the letters on the edge are seen from beyond it: without those cells none
      // of the flat ones would be.
      EXPECT_GE(found, shared == &tilted() ? 0.8 * episodes : episodes);
      std::printf("[ measured ] %s on %d x %d%s: %d of %d found\n", toString(p),
                  shared->grid.width, shared->grid.height,
                  shared == &tilted() ? " tilted 20 deg, letters on the near edge" : "", found,
                  episodes);
    }
  }
}

// A target wholly in the first view: the belief concentrates at once, and the confirming walk
// ends the search within a few moves of terminal_confirmations.
TEST(BaselinePolicies, ATargetInTheFirstViewIsConfirmedAtOnce) {
  const ObjectLibrary lib = ObjectLibrary::loadFile(kTallLetters);
  const SharedOptions& shared = reference().shared;
  for (const SearchPolicy p : {SearchPolicy::kSweep, SearchPolicy::kGreedy}) {
    const SearchOptions o = withPolicy(p);
    Scene scene;
    scene.grid = shared.grid;
    scene.target = PlacedObject{"J", 0, Cell2{9, 9}};  // 3 x 5 cells: x 9..11, y 9..13
    scene.agent_start = Cell2{10, 11};
    ASSERT_NO_THROW(scene.validate(lib));
    GridWorld world(scene, lib, shared, o.observation, 3);
    const SearchResult r = runSearchEpisode(shared, o, lib, scene, &world, 3);
    EXPECT_TRUE(searchSucceeded(r)) << toString(p);
    EXPECT_LE(r.steps, o.terminal_confirmations + 3) << toString(p);
  }
}

// The oracle knows where the target is: it walks there and confirms it, so on every scene it
// needs fewer moves than the sweep (which covers the table until it sees the target) and it
// never searches the far side of the table. It only runs with the truth, which is the true
// pose's hypothesis.
TEST(OraclePolicy, WalksStraightToTheTruthAndNeedsIt) {
  const ObjectLibrary lib = ObjectLibrary::loadFile(kTallLetters);
  const SharedOptions& shared = reference().shared;
  int fewer = 0, scenes = 0;
  for (const std::string& name : lib.names()) {
    Scene scene;
    scene.grid = shared.grid;
    scene.target = PlacedObject{name, 1, Cell2{12, 11}};
    scene.agent_start = Cell2{0, 0};
    if (!fits(scene.target, lib, scene.grid)) continue;
    int moves[2] = {0, 0};
    for (const SearchPolicy p : {SearchPolicy::kOracle, SearchPolicy::kSweep}) {
      GridWorld world(scene, lib, shared, ObservationKind::kGrid, 21);
      int farthest = 0;  // the largest distance from the target's anchor the walk went
      const SearchResult r = runSearchEpisode(
          shared, withPolicy(p), lib, scene, &world, 21, [&](const pomcp::StepRecord& s) {
            farthest = std::max(farthest, std::abs(s.agent.x - 12) + std::abs(s.agent.y - 11));
          });
      ASSERT_TRUE(searchSucceeded(r)) << toString(p) << " " << name;
      moves[p == SearchPolicy::kSweep] = r.steps;
      if (p == SearchPolicy::kOracle) {
        // From (0, 0) the oracle's way is 23 cells long; it never walks away from the target.
        EXPECT_LE(farthest, 23) << name;
      }
    }
    ++scenes;
    fewer += moves[0] < moves[1];
    EXPECT_LT(moves[0], moves[1]) << name << ": oracle " << moves[0] << ", sweep " << moves[1];
  }
  EXPECT_GE(scenes, 4);
  std::printf("[ measured ] oracle fewer moves than the sweep on %d of %d scenes\n", fewer, scenes);

  const SearchOptions o = withPolicy(SearchPolicy::kOracle);
  const PlacedObject truth{"J", 0, Cell2{9, 9}};
  try {
    SearchEpisode e(shared, o, lib.get("J"), Cell2{0, 0}, {}, 1);
    ADD_FAILURE() << "an oracle without the truth was built";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("oracle needs the target's true pose"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(SearchEpisode(shared, withPolicy(SearchPolicy::kSweep), lib.get("J"), Cell2{0, 0},
                             {}, 1, true, &truth),
               std::invalid_argument)
      << "only the oracle is given the truth";
  SearchOptions flat = o;
  flat.placement = PlacementSet::kFlat;
  const PlacedObject upright{"J", 4, Cell2{9, 9}};
  EXPECT_THROW(SearchEpisode(shared, flat, lib.get("J"), Cell2{0, 0}, {}, 1, true, &upright),
               std::invalid_argument)
      << "a truth that is none of the hypotheses";
  EXPECT_NO_THROW(SearchEpisode(shared, o, lib.get("J"), Cell2{0, 0}, {}, 1, true, &truth));
  // The true hypothesis is the one with the truth's voxels.
  const PoseSpace poses(lib.get("J"), PlacementSet::kAny, shared.grid, {});
  const int h = findTrueHypothesis(poses, lib.get("J"), truth);
  ASSERT_GE(h, 0);
  auto sortedVoxels = [&](const PlacedObject& p) {
    std::vector<Cell3> v = p.voxels(lib);
    std::sort(v.begin(), v.end(), [](const Cell3& a, const Cell3& b) {
      return std::tie(a.z, a.y, a.x) < std::tie(b.z, b.y, b.x);
    });
    return v;
  };
  EXPECT_EQ(sortedVoxels(poses[h].pose), sortedVoxels(truth));
  EXPECT_EQ(findTrueHypothesis(poses, lib.get("J"), PlacedObject{"J", 9, Cell2{9, 9}}), -1);
}

// After the first view from a corner, only the two moves into the grid are legal, and both
// bring information (the view they add is unseen); the ones off the grid are -1.
TEST(GreedyPolicy, GainsAreBitsOfTheLegalMovesOnly) {
  const ObjectLibrary lib = ObjectLibrary::loadFile(kTallLetters);
  const SharedOptions& shared = reference().shared;
  const SearchOptions o = withPolicy(SearchPolicy::kGreedy);
  Scene scene;
  scene.grid = shared.grid;
  scene.target = PlacedObject{"P", 1, Cell2{12, 12}};
  scene.agent_start = Cell2{0, 0};
  GridWorld world(scene, lib, shared, o.observation, 5);
  SearchEpisode e(shared, o, lib.get("P"), scene.agent_start, {}, 5);
  const pomcp::Decision d = e.observe(world.observe(), world.agentCell());
  ASSERT_FALSE(d.done);
  const auto g = GreedyPolicy::gains(e.model(), e.episode().planner().belief());
  EXPECT_EQ(g[kSouth], -1.0);
  EXPECT_EQ(g[kWest], -1.0);
  EXPECT_GT(g[kNorth], 0.0);
  EXPECT_GT(g[kEast], 0.0);
  EXPECT_TRUE(d.action == kNorth || d.action == kEast) << d.action;
}

TEST(BaselinePolicies, TheSameSeedGivesTheSameEpisode) {
  const ObjectLibrary lib = ObjectLibrary::loadFile(kTallLetters);
  const SharedOptions& shared = reference().shared;
  Scene scene;
  scene.grid = shared.grid;
  scene.target = PlacedObject{"Y", 2, Cell2{4, 13}};
  scene.agent_start = Cell2{15, 2};
  for (const SearchPolicy p :
       {SearchPolicy::kSweep, SearchPolicy::kGreedy, SearchPolicy::kOracle}) {
    const SearchOptions o = withPolicy(p);
    std::vector<int> moves[2];
    for (auto& m : moves) {
      GridWorld world(scene, lib, shared, o.observation, 11);
      runSearchEpisode(shared, o, lib, scene, &world, 11,
                       [&](const pomcp::StepRecord& r) { m.push_back(r.action); });
    }
    EXPECT_EQ(moves[0], moves[1]) << toString(p);
    EXPECT_GT(moves[0].size(), 5u) << toString(p);
  }
}

// Episode::setPolicy: a policy that returns a move off the grid (or no move) ends the episode
// with kError naming it; no move is made.
TEST(BaselinePolicies, AnIllegalMoveFromAPolicyEndsTheEpisodeInADefinedState) {
  const ObjectLibrary lib = ObjectLibrary::loadFile(kTallLetters);
  const SharedOptions& shared = reference().shared;
  for (const int bad : {int{kSouth}, -1, 9}) {
    SearchEpisode e(shared, reference().search, lib.get("F"), Cell2{0, 0}, {}, 1);
    e.episode().setPolicy([bad] { return bad; });
    Scene scene;
    scene.grid = shared.grid;
    scene.target = PlacedObject{"F", 0, Cell2{10, 10}};
    GridWorld world(scene, lib, shared, ObservationKind::kGrid, 1);
    const pomcp::Decision d = e.observe(world.observe(), world.agentCell());
    EXPECT_TRUE(d.done);
    EXPECT_EQ(e.episode().stopReason(), pomcp::StopReason::kError);
    EXPECT_NE(e.episode().stopMessage().find("no legal move (" + std::to_string(bad) + ")"),
              std::string::npos)
        << e.episode().stopMessage();
  }
}

TEST(BaselinePolicies, TheConfigurationNamesThePolicyAndRefusesAnUnknownOne) {
  const std::string head = "search:\n  policy: ";
  EXPECT_EQ(loadConfigurationString(head + "sweep\n").search.policy, SearchPolicy::kSweep);
  EXPECT_EQ(loadConfigurationString(head + "greedy\n").search.policy, SearchPolicy::kGreedy);
  EXPECT_EQ(reference().search.policy, SearchPolicy::kPomcp) << "the paper's is the default";
  try {
    loadConfigurationString(head + "psychic\n");
    ADD_FAILURE() << "an unknown policy was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("search.policy"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("pomcp, sweep, greedy, oracle"), std::string::npos)
        << e.what();
  }
  ConfigOverrides over;
  over.policy = "greedy";
  Configuration c = reference();
  over.applyTo(&c, "--");
  EXPECT_EQ(c.search.policy, SearchPolicy::kGreedy);
  over.policy = "walk";
  EXPECT_THROW(over.applyTo(&c, "--"), std::invalid_argument);
}

}  // namespace
}  // namespace ape
