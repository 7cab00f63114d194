// ape_perception on frames rendered by ape::sim::Simulator (worldFromScene): colour classes,
// the grid and binary observations against the ground truth, core voxels, soft equality,
// ICP, pose errors, and bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "active_pose_estimation/core/rng.h"
#include "active_pose_estimation/core/scene.h"
#include "active_pose_estimation/core/yaml_util.h"
#include "active_pose_estimation/perception/perception.h"
#include "active_pose_estimation/sim/scene_world.h"
#include "active_pose_estimation/sim/simulator.h"

namespace ape {
namespace perception {
namespace {

const std::string kSource = APE_SOURCE_DIR;
const std::string kUrdf = kSource + "/urdf/panda.urdf";

ObjectLibrary library() { return ObjectLibrary::loadFile(kSource + "/config/objects.yaml"); }

RgbImageView imageOf(const sim::RgbdFrame& f) { return {f.K.width, f.K.height, f.rgb.data()}; }
CloudView cloudOf(const sim::RgbdFrame& f) {
  return {f.points.data(), f.point_rgb.data(), f.points.size()};
}

Scene sceneWith(const PlacedObject& target, const GridSpec& grid = GridSpec()) {
  Scene s;
  s.grid = grid;
  s.target = target;
  return s;
}

// The voxels the camera truly sees as object: the target's voxels that visibleVoxels() (the
// pose model's visibility) shows past every occupied voxel.
std::vector<int> trueCoreVoxels(const Scene& scene, const ObjectLibrary& lib,
                                const Eigen::Isometry3d& pose, const Intrinsics& K,
                                const VisibilityOptions& vis) {
  const Grid3D truth = scene.groundTruth3D(lib);
  std::vector<int> occupied;
  for (int i = 0; i < truth.size(); ++i)
    if (truth[i] != CellValue::kEmpty) occupied.push_back(i);
  std::vector<int> out;
  for (int v : visibleVoxels(scene.grid, pose, K, voxelCandidates(scene.grid, pose, K), occupied,
                             vis))
    if (truth[v] == CellValue::kObject) out.push_back(v);
  return out;
}

std::vector<int> coreVoxels(const PoseObservation& o) {
  std::vector<int> out;
  for (size_t i = 0; i < o.voxels.size(); ++i)
    if (o.values[i] == CellValue::kObject) out.push_back(o.voxels[i]);
  return out;
}

std::string str(const std::vector<int>& v, const GridSpec& g) {
  std::string s;
  for (int i : v) {
    const Cell3 c = g.cell3(i);
    s += "(" + std::to_string(c.x) + "," + std::to_string(c.y) + "," + std::to_string(c.z) + ") ";
  }
  return s;
}

// ---------------------------------------------------------------- colours and options

TEST(Perception, ClassifiesTheSceneColoursUnderEveryShade) {
  const ColourClasses c;
  const sim::SceneColours colours;
  auto px = [](const Eigen::Vector3f& rgb, double shade) {
    std::array<uint8_t, 3> p;
    for (int k = 0; k < 3; ++k) p[k] = static_cast<uint8_t>(std::lround(255 * shade * rgb[k]));
    return p;
  };
  for (double shade : {0.45, 0.7, 1.0}) {  // side faces (ambient only) to top faces
    auto t = px(colours.target, shade);
    EXPECT_EQ(classifyPixel(t[0], t[1], t[2], c), PixelClass::kTarget) << shade;
    for (const auto& d : colours.distractors) {
      auto p = px(d, shade);
      EXPECT_EQ(classifyPixel(p[0], p[1], p[2], c), PixelClass::kOther) << shade;
    }
    auto o = px(colours.obstacle, shade);
    EXPECT_EQ(classifyPixel(o[0], o[1], o[2], c), PixelClass::kOther) << shade;
  }
  auto table = px(colours.table, 1.0);
  EXPECT_EQ(classifyPixel(table[0], table[1], table[2], c), PixelClass::kTable);
  // Hue wraps around 360 degrees: a red with a little blue is still red.
  EXPECT_EQ(classifyPixel(200, 20, 40, c), PixelClass::kTarget);
  const uint8_t many[6] = {200, 20, 40, 204, 204, 204};
  EXPECT_EQ(classifyPixels(many, 2, c),
            (std::vector<PixelClass>{PixelClass::kTarget, PixelClass::kTable}));
}

TEST(Perception, BadOptionsAreRefused) {
  PerceptionOptions bad;
  bad.grid_rules.min_pixels_per_cell = 0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

// ---------------------------------------------------------------- grid and binary

struct ViewStats {
  long cells = 0, right = 0;
  int tp = 0, fp = 0, fn = 0, tn = 0;
};

// Random scenes (any placement, two distractors, one obstacle) seen from random cells and
// from cells near the target; grid and binary observations against the ground truth.
ViewStats measureGridAndBinary(int scenes, int views_per_scene, uint64_t seed) {
  const ObjectLibrary lib = library();
  const PerceptionOptions opt;
  sim::Simulator sim(kUrdf);
  Rng rng(seed);
  ViewStats st;
  const auto names = lib.names();
  for (int s = 0; s < scenes; ++s) {
    RandomSceneSpec spec;
    spec.object = names[s % names.size()];
    spec.placement = PlacementSet::kAny;
    spec.distractor_objects = {names[rng.uniformInt(names.size())],
                               names[rng.uniformInt(names.size())]};
    spec.num_obstacles = 1;
    const Scene scene = randomScene(spec, lib, Rng::derive(seed, s));
    sim.setWorld(sim::worldFromScene(scene, lib));
    const Grid2D truth = scene.groundTruth2D(lib);
    const auto fp = scene.target.footprint(lib);
    for (int k = 0; k < views_per_scene; ++k) {
      Cell2 cell{static_cast<int>(rng.uniformInt(20)), static_cast<int>(rng.uniformInt(20))};
      if (k % 2 == 0) {  // half of the views near the target: positives for the detector
        const Cell2 t = fp[rng.uniformInt(fp.size())];
        cell = Cell2{std::clamp(t.x + static_cast<int>(rng.uniformInt(5)) - 2, 0, 19),
                     std::clamp(t.y + static_cast<int>(rng.uniformInt(5)) - 2, 0, 19)};
      }
      if (!sim.moveToCell(cell.x, cell.y).success) continue;
      const sim::RgbdFrame f = sim.render();
      const SearchObservation o =
          gridObservation(imageOf(f), f.camera_pose, f.K, scene.grid, opt, ObservationKind::kGrid);
      EXPECT_EQ(o.cells, visibleCells(scene.grid, f.camera_pose, f.K));
      bool seen = false;
      for (size_t i = 0; i < o.cells.size(); ++i) {
        CellValue want = truth[o.cells[i]];
        if (want == CellValue::kBlocked) want = CellValue::kOtherObject;  // dark grey
        seen |= want == CellValue::kObject;
        ++st.cells;
        st.right += o.values[i] == want;
      }
      const bool fired = gridObservation(imageOf(f), f.camera_pose, f.K, scene.grid, opt,
                                         ObservationKind::kBinary)
                             .target_seen;
      if (fired && seen) ++st.tp;
      if (fired && !seen) ++st.fp;
      if (!fired && seen) ++st.fn;
      if (!fired && !seen) ++st.tn;
    }
  }
  return st;
}

TEST(Perception, GridObservationMatchesTheTruthAtTheReferenceCamera) {
  const ViewStats st = measureGridAndBinary(42, 12, 17);
  ASSERT_GT(st.cells, 5000);
  const double share = double(st.right) / st.cells;
  const double precision = double(st.tp) / std::max(1, st.tp + st.fp);
  const double recall = double(st.tp) / std::max(1, st.tp + st.fn);
  std::printf("[ measured ] grid cells right: %.4f of %ld; binary precision %.3f recall %.3f "
              "(tp %d fp %d fn %d tn %d)\n",
              share, st.cells, precision, recall, st.tp, st.fp, st.fn, st.tn);
  EXPECT_GE(share, 0.97);
  EXPECT_GT(st.tp, 100);
  EXPECT_GE(precision, 0.95);
  EXPECT_GE(recall, 0.95);
}

TEST(Perception, GridObservationOfAKnownSceneIsExactOverIt) {
  const ObjectLibrary lib = library();
  // A flat L at (8, 8): from straight above its centre every footprint cell is right.
  const Scene scene = sceneWith(PlacedObject{"L", 0, Cell2{8, 8}});
  sim::SimOptions so;
  so.start_i = 9;
  so.start_j = 9;
  sim::Simulator sim(kUrdf, so);
  sim.setWorld(sim::worldFromScene(scene, lib));
  const sim::RgbdFrame f = sim.render();
  const SearchObservation o = gridObservation(imageOf(f), f.camera_pose, f.K, scene.grid,
                                              PerceptionOptions(), ObservationKind::kGrid);
  const Grid2D truth = scene.groundTruth2D(lib);
  ASSERT_EQ(o.cells.size(), 25u);
  for (size_t i = 0; i < o.cells.size(); ++i) EXPECT_EQ(o.values[i], truth[o.cells[i]]) << i;
}

// ---------------------------------------------------------------- voxels

struct VoxelCase {
  PlacedObject target;
  Cell2 camera;
};

PoseObservation observeScene(const Scene& scene, const ObjectLibrary& lib, Cell2 camera,
                             uint64_t noise_seed, sim::RgbdFrame* frame_out = nullptr) {
  sim::SimOptions so;
  so.start_i = camera.x;
  so.start_j = camera.y;
  so.noise.seed = noise_seed;
  sim::Simulator sim(kUrdf, so);
  sim.setWorld(sim::worldFromScene(scene, lib));
  sim::RgbdFrame f = sim.render();
  PoseObservation o = voxelObservation(cloudOf(f), f.camera_pose, f.K, scene.grid,
                                       PerceptionOptions());
  if (frame_out) *frame_out = std::move(f);
  return o;
}

TEST(Perception, CoreVoxelsOfFlatAndUprightLettersAreTheTrulyVisibleVoxels) {
  const ObjectLibrary lib = library();
  const std::vector<VoxelCase> cases = {
      {{"L", 0, {8, 8}}, {9, 9}},   {{"L", 1, {8, 8}}, {11, 9}}, {{"T", 4, {8, 8}}, {9, 8}},
      {{"T", 4, {8, 8}}, {9, 10}},  {{"H", 5, {10, 4}}, {12, 5}}, {{"U", 6, {3, 12}}, {4, 14}},
      {{"Z", 7, {14, 14}}, {13, 15}}, {{"I", 4, {5, 5}}, {5, 7}}};
  for (const auto& c : cases) {
    const Scene scene = sceneWith(c.target);
    sim::RgbdFrame f;
    const PoseObservation o = observeScene(scene, lib, c.camera, 3, &f);
    const auto want = trueCoreVoxels(scene, lib, f.camera_pose, f.K, VisibilityOptions());
    EXPECT_EQ(coreVoxels(o), want) << c.target.object << " orientation " << c.target.orientation
                                   << " camera (" << c.camera.x << "," << c.camera.y
                                   << "): got " << str(coreVoxels(o), scene.grid) << " want "
                                   << str(want, scene.grid);
    // Every voxel reported empty is truly empty.
    const Grid3D truth = scene.groundTruth3D(lib);
    for (size_t i = 0; i < o.voxels.size(); ++i)
      if (o.values[i] == CellValue::kEmpty) {
        EXPECT_EQ(truth[o.voxels[i]], CellValue::kEmpty);
      }
  }
}

TEST(Perception, UprightTStemIsCoreFromTheSideButNotFromAbove) {
  const ObjectLibrary lib = library();
  // Upright T, yaw 0: the glyph in the x-z plane at y = 8; the bar on level 2 over x = 8..10,
  // the stem at x = 9, levels 0 and 1.
  const Scene scene = sceneWith(PlacedObject{"T", 4, Cell2{8, 8}});
  const GridSpec& g = scene.grid;
  const int stem0 = g.index(Cell3{9, 8, 0}), stem1 = g.index(Cell3{9, 8, 1});
  const auto above = coreVoxels(observeScene(scene, lib, Cell2{9, 8}, 5));
  EXPECT_FALSE(std::count(above.begin(), above.end(), stem0)) << str(above, g);
  EXPECT_FALSE(std::count(above.begin(), above.end(), stem1)) << str(above, g);
  EXPECT_TRUE(std::count(above.begin(), above.end(), g.index(Cell3{9, 8, 2}))) << str(above, g);
  const auto side = coreVoxels(observeScene(scene, lib, Cell2{9, 10}, 5));
  EXPECT_TRUE(std::count(side.begin(), side.end(), stem0)) << str(side, g);
  EXPECT_TRUE(std::count(side.begin(), side.end(), stem1)) << str(side, g);
}

TEST(Perception, SoftEqualityTwoNoiseSeedsGiveTheSameCoreVoxels) {
  const ObjectLibrary lib = library();
  Scene scene = sceneWith(PlacedObject{"H", 4, Cell2{9, 9}});
  scene.distractors.push_back(PlacedObject{"O", 0, Cell2{12, 12}});
  for (Cell2 camera : {Cell2{10, 9}, Cell2{10, 11}, Cell2{12, 11}, Cell2{8, 8}}) {
    const PoseObservation a = observeScene(scene, lib, camera, 11);
    const PoseObservation b = observeScene(scene, lib, camera, 12345);
    EXPECT_EQ(coreVoxels(a), coreVoxels(b)) << camera.x << "," << camera.y;
    EXPECT_FALSE(coreVoxels(a).empty());
  }
}

TEST(Perception, DistractorVoxelsAreOtherObject) {
  const ObjectLibrary lib = library();
  Scene scene = sceneWith(PlacedObject{"I", 0, Cell2{2, 2}});
  scene.distractors.push_back(PlacedObject{"O", 0, Cell2{9, 9}});
  const PoseObservation o = observeScene(scene, lib, Cell2{9, 9}, 2);
  int other = 0;
  for (size_t i = 0; i < o.voxels.size(); ++i) {
    EXPECT_NE(o.values[i], CellValue::kObject);
    other += o.values[i] == CellValue::kOtherObject;
  }
  EXPECT_EQ(other, 4);  // the O's four top faces
}

// ---------------------------------------------------------------- geometry and ICP

TEST(Perception, ObjectPoseMapsTheGlyphCubesOntoThePoseVoxels) {
  const ObjectLibrary lib = library();
  const double c = 0.02;
  for (const Shape& shape : lib.shapes()) {
    for (int o = 0; o < Shape::kNumOrientations; ++o) {
      const PlacedObject p{shape.name(), o, Cell2{4, 6}};
      const Eigen::Isometry3d T = objectPose(p, lib, c);
      std::vector<Cell3> got;
      for (const Cell2& gc : shape.glyphCells()) {
        const Eigen::Vector3d local = o < 4 ? Eigen::Vector3d(gc.x + 0.5, gc.y + 0.5, 0.5)
                                            : Eigen::Vector3d(gc.x + 0.5, 0.5, gc.y + 0.5);
        const Eigen::Vector3d q = T * (c * local) / c;
        got.push_back(Cell3{static_cast<int>(std::floor(q.x())), static_cast<int>(std::floor(q.y())),
                            static_cast<int>(std::floor(q.z()))});
      }
      std::sort(got.begin(), got.end());
      auto want = p.voxels(lib);
      std::sort(want.begin(), want.end());
      EXPECT_EQ(got, want) << shape.name() << " " << o;
      EXPECT_NEAR(poseError(T, p, lib, c).translation_m, 0.0, 1e-12);
    }
  }
  // A flat I turned by 180 degrees has the same voxels: no error against either frame.
  const PlacedObject i0{"I", 0, Cell2{3, 3}}, i2{"I", 2, Cell2{3, 3}};
  const PoseError e = poseError(objectPose(i2, lib, c), i0, lib, c);
  EXPECT_NEAR(e.translation_m, 0.0, 1e-12);
  EXPECT_NEAR(e.rotation_rad, 0.0, 1e-12);
  // A flat L one cell off: 20 mm.
  EXPECT_NEAR(poseError(objectPose(PlacedObject{"L", 0, {4, 3}}, lib, c),
                        PlacedObject{"L", 0, {3, 3}}, lib, c).translation_m, 0.02, 1e-12);
}

TEST(Perception, ModelCloudHasOuterFacesOnly) {
  const double c = 0.02;
  // Two cubes side by side: 2 tops and 6 sides (no bottoms, not the shared face).
  const auto pts = modelCloud({Cell3{0, 0, 0}, Cell3{1, 0, 0}}, c, 4);
  EXPECT_EQ(pts.size(), 8u * 16u);
  for (const auto& p : pts) {
    EXPECT_GT(p.z(), 0.0);  // nothing on the table
    EXPECT_FALSE(std::abs(p.x() - c) < 1e-12 && p.z() < c - 1e-12 && p.y() > 0 && p.y() < c)
        << "inner face";
  }
}

Eigen::Isometry3d offset(double mm, double deg, const Eigen::Vector3d& about) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(deg * M_PI / 180, Eigen::Vector3d(0.3, -0.2, 1).normalized())
                   .toRotationMatrix();
  const Eigen::Vector3d t = Eigen::Vector3d(0.6, 0.8, 0.3).normalized() * mm * 1e-3;
  // Rotation about `about` (the object's middle), then the shift.
  T.translation() = about - T.linear() * about + t;
  return T;
}

void expectRecovers(const Eigen::Isometry3d& applied, const IcpResult& r) {
  ASSERT_TRUE(r.converged);
  const Eigen::Isometry3d residual = r.correction * applied;  // identity when recovered
  const Eigen::Vector3d probe(0.2, 0.2, 0.02);                 // near the objects
  std::printf("[ measured ] ICP residual %.3f mm, %.3f deg (%d iterations)\n",
              1e3 * (residual * probe - probe).norm(),
              Eigen::AngleAxisd(residual.linear()).angle() * 180 / M_PI, r.iterations);
  EXPECT_LT((residual * probe - probe).norm(), 1e-3);
  EXPECT_LT(Eigen::AngleAxisd(residual.linear()).angle(), 0.5 * M_PI / 180);
}

TEST(Perception, IcpRecoversAKnownOffsetOfTheModelCloud) {
  const ObjectLibrary lib = library();
  const double c = 0.02;
  for (const PlacedObject& p : {PlacedObject{"L", 1, {9, 9}}, PlacedObject{"T", 4, {9, 9}}}) {
    const auto voxels = p.voxels(lib);
    const auto truth = modelCloud(voxels, c, 13);  // not on the model's sample lattice
    Eigen::Vector3d mid = Eigen::Vector3d::Zero();
    for (const auto& q : truth) mid += q;
    mid /= truth.size();
    const Eigen::Isometry3d T = offset(4.0, 3.0, mid);
    std::vector<Eigen::Vector3d> model;
    for (const auto& q : modelCloud(voxels, c, IcpOptions().model_samples_per_edge))
      model.push_back(T * q);
    // Synthetic: the exact surface, densely sampled.
    expectRecovers(T, refineByIcp(truth, model, 200));
    // Rendered: the target's points of five noisy views (1 mm depth noise), as the pose phase
    // accumulates them.
    const Scene scene = sceneWith(p);
    sim::SimOptions so;
    so.start_i = 10;
    so.start_j = 10;
    sim::Simulator sim(kUrdf, so);
    sim.setWorld(sim::worldFromScene(scene, lib));
    std::vector<Eigen::Vector3d> observed;
    for (Cell2 cam : {Cell2{10, 10}, Cell2{12, 10}, Cell2{12, 12}, Cell2{10, 12}, Cell2{8, 10}}) {
      ASSERT_TRUE(sim.moveToCell(cam.x, cam.y).success);
      const sim::RgbdFrame f = sim.render();
      const auto pts = targetPoints(cloudOf(f), f.camera_pose, ColourClasses());
      observed.insert(observed.end(), pts.begin(), pts.end());
    }
    ASSERT_GT(observed.size(), 500u);
    const IcpResult r = refineByIcp(downsample(observed, 0.002), model, 200);
    expectRecovers(T, r);
    std::printf("[ measured ] %s: ICP fitness %.3g m^2 after %d iterations\n", p.object.c_str(),
                r.fitness, r.iterations);
  }
}

TEST(Perception, IcpWithTooFewPointsReturnsTheIdentity) {
  const IcpResult r = refineByIcp({}, modelCloud({Cell3{0, 0, 0}}, 0.02));
  EXPECT_FALSE(r.converged);
  EXPECT_TRUE(r.correction.isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_THROW(refineByIcp({}, {}, 0), std::invalid_argument);
}

// ---------------------------------------------------------------- bad input

TEST(Perception, BadImagesAreRefusedAndNanPointsSkipped) {
  const ObjectLibrary lib = library();
  const Scene scene = sceneWith(PlacedObject{"L", 0, Cell2{8, 8}});
  sim::RgbdFrame f;
  const PoseObservation clean = observeScene(scene, lib, Cell2{9, 9}, 4, &f);
  const PerceptionOptions opt;
  // Wrong size, null data.
  RgbImageView small{32, 32, f.rgb.data()};
  EXPECT_THROW(gridObservation(small, f.camera_pose, f.K, scene.grid, opt, ObservationKind::kGrid),
               std::invalid_argument);
  EXPECT_THROW(gridObservation(RgbImageView{64, 64, nullptr}, f.camera_pose, f.K, scene.grid, opt,
                               ObservationKind::kBinary),
               std::invalid_argument);
  EXPECT_THROW(voxelObservation(CloudView{nullptr, nullptr, 10}, f.camera_pose, f.K, scene.grid, opt),
               std::invalid_argument);
  Intrinsics bad_k = f.K;
  bad_k.fx = 0;
  EXPECT_THROW(gridObservation(imageOf(f), f.camera_pose, bad_k, scene.grid, opt,
                               ObservationKind::kGrid),
               std::invalid_argument);
  // An empty cloud and an all-NaN cloud: nothing seen, nothing reported.
  EXPECT_TRUE(voxelObservation(CloudView{}, f.camera_pose, f.K, scene.grid, opt).voxels.empty());
  std::vector<Eigen::Vector3f> nan(f.points.size(),
                                   Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  const PoseObservation none =
      voxelObservation(CloudView{nan.data(), f.point_rgb.data(), nan.size()}, f.camera_pose, f.K,
                       scene.grid, opt);
  EXPECT_TRUE(none.voxels.empty());
  EXPECT_TRUE(targetPoints(CloudView{nan.data(), f.point_rgb.data(), nan.size()}, f.camera_pose,
                           opt.colours)
                  .empty());
  // Every tenth point lost: no crash, and no voxel is called object that the clean frame
  // did not call object.
  std::vector<Eigen::Vector3f> holes = f.points;
  for (size_t i = 0; i < holes.size(); i += 10) holes[i].x() = std::numeric_limits<float>::quiet_NaN();
  const PoseObservation holed =
      voxelObservation(CloudView{holes.data(), f.point_rgb.data(), holes.size()}, f.camera_pose,
                       f.K, scene.grid, opt);
  const auto clean_core = coreVoxels(clean);
  for (int v : coreVoxels(holed))
    EXPECT_TRUE(std::binary_search(clean_core.begin(), clean_core.end(), v));
}

}  // namespace
}  // namespace perception
}  // namespace ape
