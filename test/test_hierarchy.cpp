// The hierarchy layer: the check of an estimate against a truth (the oracle of every
// end-to-end test), the one success rule, the final estimate, the named seed streams and the
// chain search -> hand-off -> pose -> refinement in the grid world.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "active_pose_estimation/config/configuration.h"
#include "active_pose_estimation/core/rng.h"
#include "active_pose_estimation/hierarchy/estimate.h"
#include "active_pose_estimation/hierarchy/hierarchy.h"
#include "active_pose_estimation/hierarchy/success.h"
#include "active_pose_estimation/perception/perception.h"

namespace ape {
namespace {

// Test letters of our own: an asymmetric J, a square (the same cubes under a quarter turn) and
// a bar (the same cubes under a half turn).
ObjectLibrary letters() {
  return ObjectLibrary::loadString(
      "objects:\n"
      "  - {name: J, glyph: ['.#', '.#', '##']}\n"
      "  - {name: Q, glyph: ['##', '##']}\n"
      "  - {name: W, glyph: ['###']}\n");
}

constexpr double kCell = 0.02;

std::vector<Cell3> voxelsOf(const PlacedObject& p, const ObjectLibrary& lib) {
  return p.voxels(lib);
}

Eigen::Isometry3d poseOf(const PlacedObject& p, const ObjectLibrary& lib) {
  return perception::objectPose(p, lib, kCell);
}

TEST(CheckEstimate, TheTruthItselfIsRightAndAnyOtherPoseIsNot) {
  const ObjectLibrary lib = letters();
  const PlacedObject truth{"J", 1, Cell2{4, 5}};
  const EstimateCheck same = checkEstimate(truth, voxelsOf(truth, lib), poseOf(truth, lib),
                                           truth, lib, kCell);
  EXPECT_TRUE(same.cells_equal) << same.text;
  EXPECT_NEAR(same.translation_m, 0.0, 1e-12);
  EXPECT_NEAR(same.rotation_rad, 0.0, 1e-12);
  EXPECT_TRUE(same.within(SuccessRule{}));
  EXPECT_NE(same.text.find("cells equal"), std::string::npos) << same.text;

  // One cell over: other voxels, a pose one cell away.
  const PlacedObject over{"J", 1, Cell2{5, 5}};
  const EstimateCheck shifted =
      checkEstimate(over, voxelsOf(over, lib), poseOf(over, lib), truth, lib, kCell);
  EXPECT_FALSE(shifted.cells_equal);
  EXPECT_NEAR(shifted.translation_m, kCell, 1e-12);
  EXPECT_FALSE(shifted.within(SuccessRule{}));
  EXPECT_NE(shifted.text.find("DIFFER"), std::string::npos) << shifted.text;

  // Another orientation of the asymmetric J: other voxels and a turned frame.
  const PlacedObject turned{"J", 3, Cell2{4, 5}};
  const EstimateCheck t =
      checkEstimate(turned, voxelsOf(turned, lib), poseOf(turned, lib), truth, lib, kCell);
  EXPECT_FALSE(t.cells_equal);
  EXPECT_NEAR(t.rotation_rad, M_PI, 1e-9);
}

TEST(CheckEstimate, TheVoxelsAreComparedAsASetAndThePoseByTheRulesTolerances) {
  const ObjectLibrary lib = letters();
  const PlacedObject truth{"J", 0, Cell2{9, 2}};
  std::vector<Cell3> unsorted = voxelsOf(truth, lib);
  std::reverse(unsorted.begin(), unsorted.end());
  Eigen::Isometry3d off = poseOf(truth, lib);
  off.translation() += Eigen::Vector3d(0.003, 0.0, 0.0);
  const EstimateCheck c = checkEstimate(truth, unsorted, off, truth, lib, kCell);
  EXPECT_TRUE(c.cells_equal) << "the order of the voxels must not matter";
  EXPECT_NEAR(c.translation_m, 0.003, 1e-12);
  EXPECT_TRUE(c.within(SuccessRule{0.005, 0.05}));
  EXPECT_FALSE(c.within(SuccessRule{0.002, 0.05})) << "3 mm off is beyond a 2 mm rule";

  // A turn about the vertical through the frame's origin, beyond the rule's 0.05 rad.
  Eigen::Isometry3d turned = poseOf(truth, lib);
  turned.linear() = turned.linear() * Eigen::AngleAxisd(0.06, Eigen::Vector3d::UnitZ()).matrix();
  const EstimateCheck r = checkEstimate(truth, voxelsOf(truth, lib), turned, truth, lib, kCell);
  EXPECT_TRUE(r.cells_equal);
  EXPECT_NEAR(r.rotation_rad, 0.06, 1e-9);
  EXPECT_FALSE(r.within(SuccessRule{}));
  EXPECT_TRUE(r.within(SuccessRule{0.005, 0.07}));

  // The right pose with a voxel missing is not right.
  std::vector<Cell3> missing = voxelsOf(truth, lib);
  missing.pop_back();
  EXPECT_FALSE(checkEstimate(truth, missing, poseOf(truth, lib), truth, lib, kCell).within(
      SuccessRule{}));
}

TEST(CheckEstimate, SymmetricLettersAreJudgedByTheirVoxelsNotTheirFrame) {
  const ObjectLibrary lib = letters();
  // The square turned by a quarter turn, the bar by a half turn: the same cubes, another
  // frame. The error is the nearest frame's of the true voxels: none.
  for (const auto& [truth, other] :
       {std::pair{PlacedObject{"Q", 0, Cell2{6, 6}}, PlacedObject{"Q", 1, Cell2{6, 6}}},
        std::pair{PlacedObject{"W", 0, Cell2{3, 8}}, PlacedObject{"W", 2, Cell2{3, 8}}},
        std::pair{PlacedObject{"W", 4, Cell2{3, 8}}, PlacedObject{"W", 6, Cell2{3, 8}}}}) {
    std::vector<Cell3> a = voxelsOf(truth, lib), b = voxelsOf(other, lib);
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    ASSERT_EQ(a, b) << truth.object << ": the test needs two frames of one voxel set";
    ASSERT_GT(Eigen::AngleAxisd(poseOf(truth, lib).linear().transpose() *
                                poseOf(other, lib).linear())
                  .angle(),
              1.0)
        << "the frames differ by a turn";
    const EstimateCheck c =
        checkEstimate(other, voxelsOf(other, lib), poseOf(other, lib), truth, lib, kCell);
    EXPECT_TRUE(c.within(SuccessRule{})) << c.text;
    EXPECT_NEAR(c.rotation_rad, 0.0, 1e-9) << truth.object;
    EXPECT_NEAR(c.translation_m, 0.0, 1e-12) << truth.object;
  }
}

TEST(CheckEstimate, RefusesATruthOfAnUnknownObject) {
  const ObjectLibrary lib = letters();
  const PlacedObject truth{"K", 0, Cell2{1, 1}};
  EXPECT_THROW(checkEstimate(truth, {}, Eigen::Isometry3d::Identity(), truth, lib, kCell),
               std::invalid_argument);
  EXPECT_THROW((SuccessRule{std::nan(""), 0.05}.validate()), std::invalid_argument);
  EXPECT_THROW((SuccessRule{0.005, -1.0}.validate()), std::invalid_argument);
}

TEST(Success, EndToEndNeedsBothPhasesConcludedAndTheRightEstimate) {
  const ObjectLibrary lib = letters();
  const PlacedObject truth{"J", 2, Cell2{7, 7}};
  SearchResult search;
  search.stop = pomcp::StopReason::kTerminal;
  search.truth = truth.footprint(lib);
  search.estimate = search.truth;
  PoseResult pose;
  pose.stop = pomcp::StopReason::kTerminal;
  pose.true_voxels = voxelsOf(truth, lib);
  std::sort(pose.true_voxels.begin(), pose.true_voxels.end());
  pose.estimated_voxels = pose.true_voxels;
  const EstimateCheck right =
      checkEstimate(truth, voxelsOf(truth, lib), poseOf(truth, lib), truth, lib, kCell);
  const SuccessRule rule;

  EpisodeSuccess s = judgeEpisode(search, &pose, &right, rule);
  EXPECT_TRUE(s.search && s.pose && s.end_to_end);
  // The settle rule concludes a phase as the terminal rule does.
  SearchResult search_settled = search;
  search_settled.stop = pomcp::StopReason::kSettled;
  PoseResult pose_settled = pose;
  pose_settled.stop = pomcp::StopReason::kSettled;
  s = judgeEpisode(search_settled, &pose_settled, &right, rule);
  EXPECT_TRUE(s.search && s.pose && s.end_to_end);
  // The budget ran out with the right estimate: right, but not by the rule.
  PoseResult budget = pose;
  budget.stop = pomcp::StopReason::kBudget;
  s = judgeEpisode(search, &budget, &right, rule);
  EXPECT_TRUE(s.search);
  EXPECT_FALSE(s.pose);
  EXPECT_FALSE(s.end_to_end);
  SearchResult search_budget = search;
  search_budget.stop = pomcp::StopReason::kBudget;
  EXPECT_FALSE(judgeEpisode(search_budget, &pose, &right, rule).end_to_end);
  EXPECT_FALSE(endToEndSucceeded(false, true, right, rule));
  EXPECT_FALSE(endToEndSucceeded(true, false, right, rule));
  EXPECT_TRUE(endToEndSucceeded(true, true, right, rule));
  // A terminal search on the wrong footprint is no search success ...
  SearchResult wrong = search;
  wrong.estimate = PlacedObject{"J", 2, Cell2{8, 7}}.footprint(lib);
  EXPECT_FALSE(judgeEpisode(wrong, &pose, &right, rule).search);
  // ... but the end to end judges the final estimate: the pose phase may correct it.
  EXPECT_TRUE(judgeEpisode(wrong, &pose, &right, rule).end_to_end);
  // A wrong estimate, or none (the pose phase did not run), is no end-to-end success.
  const PlacedObject over{"J", 2, Cell2{8, 7}};
  const EstimateCheck wrong_check =
      checkEstimate(over, voxelsOf(over, lib), poseOf(over, lib), truth, lib, kCell);
  EXPECT_FALSE(judgeEpisode(search, &pose, &wrong_check, rule).end_to_end);
  s = judgeEpisode(search, nullptr, nullptr, rule);
  EXPECT_TRUE(s.search);
  EXPECT_FALSE(s.pose || s.end_to_end);
}

// Off the grid the estimate is judged as a pose estimator is: 5 mm and 5 deg, whatever its
// voxels; a symmetric letter turned by its symmetry is the same pose.
TEST(CheckEstimate, OffTheGridThePoseIsJudgedByItsErrorAlone) {
  const ObjectLibrary lib = letters();
  const SuccessRule rule;
  const PlacedObject truth =
      placeOffGrid("J", Placement::kFlat, OffGridPose{8.5, 7.5, 30.0 * M_PI / 180.0}, lib);
  const PlacedObject nearest{"J", truth.orientation, truth.anchor, std::nullopt};
  const Eigen::Isometry3d T = poseOf(truth, lib);
  // The centroid of the J's cubes in the table frame, to turn about it.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& q : truth.cubeCentres(lib)) centroid += kCell * q;
  centroid /= 4.0;
  auto turned = [&](double deg) {
    Eigen::Isometry3d R = Eigen::Isometry3d::Identity();
    R.translate(centroid);
    R.rotate(Eigen::AngleAxisd(deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()));
    R.translate(-centroid);
    return R * T;
  };
  auto shifted = [&](double mm) {
    Eigen::Isometry3d S = T;
    S.pretranslate(Eigen::Vector3d(mm * 1e-3, 0.0, 0.0));
    return S;
  };
  auto check = [&](const Eigen::Isometry3d& pose) {
    return checkEstimate(nearest, voxelsOf(nearest, lib), pose, truth, lib, kCell);
  };
  const EstimateCheck exact = check(T);
  EXPECT_TRUE(exact.off_grid);
  EXPECT_NEAR(exact.translation_m, 0.0, 1e-12);
  EXPECT_NEAR(exact.rotation_rad, 0.0, 1e-9);
  EXPECT_TRUE(exact.within(rule)) << exact.text;
  EXPECT_TRUE(check(shifted(4.0)).within(rule));
  EXPECT_FALSE(check(shifted(6.0)).within(rule));
  EXPECT_TRUE(check(turned(4.0)).within(rule));
  EXPECT_NEAR(check(turned(6.0)).translation_m, 0.0, 1e-12);  // turned about the centroid
  EXPECT_FALSE(check(turned(6.0)).within(rule));
  // The discrete hypothesis nearest by the cells is 30 deg off: wrong.
  EXPECT_FALSE(check(poseOf(nearest, lib)).within(rule));

  // The square Q turned by 90 (or 180) deg about its centre: the same cubes, right.
  const PlacedObject q =
      placeOffGrid("Q", Placement::kFlat, OffGridPose{6.3, 9.1, 20.0 * M_PI / 180.0}, lib);
  for (double quarter : {1.0, 2.0, 3.0}) {
    PlacedObject same = q;
    same.off_grid->yaw_rad += quarter * M_PI / 2.0;
    const EstimateCheck c =
        checkEstimate(same, voxelsOf(same, lib), poseOf(same, lib), q, lib, kCell);
    EXPECT_NEAR(c.rotation_rad, 0.0, 1e-9) << quarter;
    EXPECT_NEAR(c.translation_m, 0.0, 1e-12) << quarter;
    EXPECT_TRUE(c.within(rule));
  }
  // The J is not symmetric: a half turn is 180 deg off.
  PlacedObject flipped = truth;
  flipped.off_grid->yaw_rad += M_PI;
  EXPECT_NEAR(check(poseOf(flipped, lib)).rotation_rad, M_PI, 1e-9);
}

// Off the grid the search is right when the truth lies in its top hypothesis's basin: the
// cubes' centroids at most a cell apart, the turn between them at most 50 deg.
TEST(Success, OffTheGridTheSearchIsRightWhenTheTruthIsInItsHypothesissBasin) {
  SearchResult search;
  search.stop = pomcp::StopReason::kTerminal;
  search.truth_off_grid = true;
  search.cell_size_m = kCell;
  search.top_error = PoseError{0.014, 45.0 * M_PI / 180.0};  // the farthest nearest hypothesis
  EXPECT_TRUE(searchSucceeded(search));
  search.top_error = PoseError{0.021, 0.0};
  EXPECT_FALSE(searchSucceeded(search));
  search.top_error = PoseError{0.0, 60.0 * M_PI / 180.0};
  EXPECT_FALSE(searchSucceeded(search));
  search.top_error = PoseError{0.01, 0.1};
  search.stop = pomcp::StopReason::kBudget;
  EXPECT_FALSE(searchSucceeded(search));
}

TEST(SeedStreams, EachPartOfAnEpisodeDrawsFromItsOwnStream) {
  const uint64_t seed = 12345;
  const SeedStream streams[] = {SeedStream::kScene,          SeedStream::kSearchPlanner,
                                SeedStream::kWorldNoise,     SeedStream::kDistractors,
                                SeedStream::kPoseWorldNoise, SeedStream::kPosePlanner};
  std::vector<uint64_t> seeds;
  for (SeedStream s : streams) seeds.push_back(Rng::derive(seed, s));
  std::sort(seeds.begin(), seeds.end());
  EXPECT_EQ(std::unique(seeds.begin(), seeds.end()), seeds.end()) << "two streams coincide";

  const ObjectLibrary lib = letters();
  RandomSceneSpec spec;
  spec.object = "J";
  spec.placement = PlacementSet::kAny;
  const Scene a = drawEpisodeScene(spec, 2, lib, seed), b = drawEpisodeScene(spec, 2, lib, seed);
  EXPECT_EQ(a.target.anchor, b.target.anchor);
  EXPECT_EQ(a.target.orientation, b.target.orientation);
  ASSERT_EQ(a.distractors.size(), 2u);
  for (size_t i = 0; i < a.distractors.size(); ++i) {
    EXPECT_EQ(a.distractors[i].object, b.distractors[i].object);
    EXPECT_EQ(a.distractors[i].anchor, b.distractors[i].anchor);
  }
  // Another episode seed, another scene (over a few, not every pair need differ).
  int differ = 0;
  for (uint64_t s = 1; s <= 5; ++s) {
    const Scene c = drawEpisodeScene(spec, 2, lib, seed + s);
    differ += c.target.anchor != a.target.anchor || c.target.orientation != a.target.orientation;
  }
  EXPECT_GE(differ, 4);
}

// The shipped configuration on a scene of the test letters.
struct Chain {
  ObjectLibrary lib = letters();
  Configuration config = loadConfigurationFile(std::string(APE_SOURCE_DIR) + "/config/ape.yaml");
  Scene scene;
  Chain() {
    scene.grid = config.shared.grid;
    scene.target = PlacedObject{"J", 5, Cell2{11, 9}};  // upright, out of the first view
    scene.validate(lib);
  }
  HierarchyResult run(uint64_t seed, const HierarchyOptions& options = {}) {
    GridHierarchyWorld world(scene, lib, config.shared, config.search.observation, seed);
    return runHierarchy(config, lib, scene, world, seed, options);
  }
};

TEST(Hierarchy, TheChainFindsTheTruthAndJudgesItByTheOneRule) {
  Chain c;
  const HierarchyResult r = c.run(7);
  ASSERT_TRUE(r.pose_ran) << "the search ended " << pomcp::toString(r.search.stop);
  ASSERT_TRUE(r.estimate.has_value());
  ASSERT_TRUE(r.check.has_value());
  EXPECT_FALSE(r.refined) << "the grid world sees no points";
  std::vector<Cell3> truth = c.scene.target.voxels(c.lib);
  std::sort(truth.begin(), truth.end());
  EXPECT_EQ(r.estimate->voxels, truth);
  EXPECT_TRUE(r.success.search);
  EXPECT_TRUE(r.success.pose);
  EXPECT_TRUE(r.success.end_to_end) << r.check->text;
  EXPECT_EQ(r.success.end_to_end,
            endToEndSucceeded(r.search.concluded(), r.pose.concluded(), *r.check, SuccessRule{}));
  // The estimate: its belief share, no points to fit (confidence 0), a spread that is a
  // covariance (symmetric, no negative eigenvalue).
  EXPECT_GT(r.estimate->top_share, 0.0);
  EXPECT_LE(r.estimate->top_share, 1.0 + 1e-12);
  EXPECT_EQ(r.estimate->confidence, 0.0);
  Eigen::Matrix<double, 6, 6> C;
  for (int i = 0; i < 36; ++i) C(i / 6, i % 6) = r.estimate->covariance[i];
  EXPECT_LT((C - C.transpose()).cwiseAbs().maxCoeff(), 1e-15);
  using Solver = Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>>;
  EXPECT_GE(Solver(C).eigenvalues().minCoeff(), -1e-15);
  // The same seed repeats the episode; the search alone stops before the pose phase.
  const HierarchyResult again = c.run(7);
  EXPECT_EQ(again.search.steps, r.search.steps);
  EXPECT_EQ(again.pose.steps, r.pose.steps);
  EXPECT_EQ(again.estimate->discrete.anchor, r.estimate->discrete.anchor);
  HierarchyOptions search_only;
  search_only.with_pose = false;
  const HierarchyResult s = c.run(7, search_only);
  EXPECT_EQ(s.search.steps, r.search.steps);
  EXPECT_FALSE(s.pose_ran);
  EXPECT_FALSE(s.estimate.has_value());
  EXPECT_FALSE(s.success.end_to_end);
}

TEST(Hierarchy, ACancelEndsTheEpisodeAsNoResult) {
  Chain c;
  int asked = 0;
  HierarchyOptions options;
  options.cancelled = [&] { return ++asked > 3; };
  const HierarchyResult r = c.run(7, options);
  EXPECT_TRUE(r.cancelled());
  EXPECT_EQ(r.search.stop, pomcp::StopReason::kCancelled);
  EXPECT_FALSE(r.pose_ran);
}

TEST(Hierarchy, AScenesGridMustBeTheConfigurations) {
  Chain c;
  c.scene.grid.width = 21;
  EXPECT_THROW(c.run(1), std::invalid_argument);
}

// An upright J far from the start, and near it an upright Q of the J's colour whose footprint
// (two cells in a row) is an upright J's too: by its footprint the search cannot tell them
// apart, the pose phase can.
struct SameColourChain : Chain {
  SameColourChain() {
    scene.target = PlacedObject{"J", 4, Cell2{14, 15}};
    PlacedObject q{"Q", 4, Cell2{3, 2}};
    q.colour = PlacedObject::kTargetColour;
    scene.distractors = {q};
    scene.validate(lib);
    config.shared.error.same_colour_distractors = true;
  }
};

TEST(Hierarchy, APosePhaseRefutesAnObjectOfTheTargetsColourAndTheSearchGoesOn) {
  SameColourChain c;
  int refuted_somewhere = 0;
  for (uint64_t seed : {3u, 5u, 7u}) {
    const HierarchyResult r = c.run(seed);
    SCOPED_TRACE("seed " + std::to_string(seed));
    refuted_somewhere += r.refuted > 0;
    EXPECT_FALSE(r.success.on_distractor);
    EXPECT_TRUE(r.success.end_to_end) << "search " << pomcp::toString(r.search.stop)
                                      << ", pose " << pomcp::toString(r.pose.stop);
    if (r.refuted > 0) {
      EXPECT_GT(r.refuted_pose_steps, 0);
      EXPECT_EQ(r.pose.stop, pomcp::StopReason::kTerminal) << "the last pose phase is the J's";
    }
  }
  EXPECT_GT(refuted_somewhere, 0) << "the Q lies in the search's way: some run should meet it";
  // Without the assumption the same scenes end on the Q in some run: the search takes its
  // footprint for the J's, and the pose phase believes it.
  c.config.shared.error.same_colour_distractors = false;
  int on_q = 0;
  for (uint64_t seed : {3u, 5u, 7u}) on_q += c.run(seed).success.on_distractor;
  EXPECT_GT(on_q, 0);
}

TEST(Hierarchy, SameColouredDistractorsAreOfAnotherShapeAndOtherwiseAsBefore) {
  const ObjectLibrary lib = letters();
  RandomSceneSpec spec;
  spec.object = "J";
  spec.placement = PlacementSet::kAny;
  int mixed_same = 0;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    const Scene other = drawEpisodeScene(spec, 3, lib, seed);
    const Scene same = drawEpisodeScene(spec, 3, lib, seed, DistractorColour::kSame);
    const Scene mixed = drawEpisodeScene(spec, 3, lib, seed, DistractorColour::kMixed);
    for (const PlacedObject& d : other.distractors) EXPECT_FALSE(d.targetColoured());
    for (const PlacedObject& d : same.distractors) {
      EXPECT_TRUE(d.targetColoured());
      EXPECT_NE(d.object, "J");
    }
    for (const PlacedObject& d : mixed.distractors) mixed_same += d.targetColoured();
    // The target's pose is drawn on its own stream: the colours change the distractors only.
    EXPECT_EQ(same.target.anchor, other.target.anchor);
    EXPECT_EQ(same.target.orientation, other.target.orientation);
  }
  EXPECT_GT(mixed_same, 10);
  EXPECT_LT(mixed_same, 50);
  EXPECT_EQ(distractorColourFromString("mixed"), DistractorColour::kMixed);
  EXPECT_STREQ(toString(DistractorColour::kSame), "same");
  EXPECT_THROW(distractorColourFromString("red"), std::invalid_argument);
  // A library of one shape has nothing to draw a same-coloured distractor from.
  const ObjectLibrary one = ObjectLibrary::loadString("objects: [{name: J, glyph: ['#']}]\n");
  spec.object = "J";
  EXPECT_THROW(drawEpisodeScene(spec, 1, one, 1, DistractorColour::kSame), std::invalid_argument);
}

TEST(FinalEstimate, IsRefinedOntoTheObservedPointsAndScoredByTheirFit) {
  Chain c;
  // Rebuild the final pose episode's situation: the estimate from points that lie on the
  // true object's faces, 1.5 mm off the discrete pose, must move onto them and fit them.
  std::vector<Eigen::Vector3d> points =
      perception::modelCloud(c.scene.target.voxels(c.lib), kCell, 8);
  for (auto& p : points) p += Eigen::Vector3d(0.0015, 0.0, 0.0);
  // A pose episode whose belief is the hand-off of the truth alone.
  BeliefHandOff h;
  h.object = c.scene.target.object;
  h.grid = c.config.shared.grid;
  h.map = Grid2D(h.grid.width, h.grid.height);
  h.agent = Cell2{11, 9};
  h.particles = {{1.0, c.scene.target}};
  PoseEpisode pose(c.config.shared, c.config.pose, c.lib.get("J"), h.agent, {}, 3, &h);
  EXPECT_FALSE(finalEstimate(pose, c.lib, kCell, points, c.config.perception.icp).has_value())
      << "no estimate before the first view";
  PoseGridWorld world(c.scene, c.lib, c.config.shared, h.agent, 5);
  pose.observe(world.observe(), h.agent);
  const std::optional<PoseEstimate> after_view =
      finalEstimate(pose, c.lib, kCell, points, c.config.perception.icp);
  ASSERT_TRUE(after_view.has_value());
  const PoseEstimate& e = *after_view;
  EXPECT_EQ(e.discrete.anchor, c.scene.target.anchor);
  EXPECT_TRUE(e.refined.corrected);
  EXPECT_NEAR((e.refined.pose.translation() - e.refined.discrete.translation()).x(), 0.0015,
              3e-4);
  EXPECT_GT(e.refined.fit.inlier_fraction, 0.95);
  EXPECT_NEAR(e.confidence, e.top_share * e.refined.fit.inlier_fraction, 1e-12);
  EXPECT_GT(e.confidence, 0.5);
  // The spread holds the belief's second moment and the fit's residual on each axis.
  EXPECT_TRUE(std::isfinite(e.positionSpreadM()));
  EXPECT_GE(e.positionSpreadM(), std::sqrt(3.0) * e.refined.fit.rms_m - 1e-12);
  // Without points the estimate stays discrete, with no confidence.
  const PoseEstimate d = *finalEstimate(pose, c.lib, kCell, {}, c.config.perception.icp);
  EXPECT_FALSE(d.refined.corrected);
  EXPECT_TRUE(d.refined.pose.isApprox(d.refined.discrete, 0.0));
  EXPECT_EQ(d.confidence, 0.0);
}

}  // namespace
}  // namespace ape
