// ape_perception on frames rendered by ape::sim::Simulator (worldFromScene): colour classes,
// the grid and binary observations against the ground truth, core voxels, soft equality,
// ICP, pose errors, and bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "active_pose_estimation/core/rng.h"
#include "active_pose_estimation/core/scene.h"
#include "active_pose_estimation/core/yaml_util.h"
#include "active_pose_estimation/perception/nearest_points.h"
#include "active_pose_estimation/perception/perception.h"
#include "active_pose_estimation/sim/scene_world.h"
#include "active_pose_estimation/sim/sensor_profile.h"
#include "active_pose_estimation/sim/simulator.h"
#include "calibration.h"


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

// The shared options (default rules and visibility) on a scene's grid.
SharedOptions on(const GridSpec& grid) {
  SharedOptions s;
  s.grid = grid;
  return s;
}

Scene sceneWith(const PlacedObject& target, const GridSpec& grid = GridSpec()) {
  Scene s;
  s.grid = grid;
  s.target = target;
  return s;
}

// A simulator over the scene, its camera first over `start`, with the sensor profile given
// (default: ideal).
std::unique_ptr<sim::Simulator> simulatorOver(const Scene& scene, const ObjectLibrary& lib,
                                              Cell2 start,
                                              const sim::SensorProfile& sensor = {}) {
  sim::SimOptions so;
  so.start = start;
  so.sensor = sensor;
  auto sim = std::make_unique<sim::Simulator>(kUrdf, so);
  sim->setWorld(sim::worldFromScene(scene, lib));
  return sim;
}

// ---------------------------------------------------------------- independent references
// Written here from the geometry alone -- the camera pose, the intrinsics and the true voxels
// as boxes -- and sharing no code with core/camera.cpp (visibleCells, voxelCandidates,
// visibleVoxels), which the code under test is built on.

// The ray through image point (u, v) (pixel units, corner of pixel (0, 0) at (0, 0)), table frame.
Eigen::Vector3d rayThrough(const Eigen::Isometry3d& pose, const Intrinsics& K, double u, double v) {
  return pose.linear() * Eigen::Vector3d((u - K.cx) / K.fx, (v - K.cy) / K.fy, 1.0);
}

// The table cells whose centres the image shows: inside the quadrilateral where the rays of the
// image's four corners meet the table plane (the camera looks down on it).
std::vector<int> footprintCells(const GridSpec& g, const Eigen::Isometry3d& pose,
                                const Intrinsics& K, bool whole_cell) {
  const Eigen::Vector3d o = pose.translation();
  std::vector<Eigen::Vector2d> quad;
  for (const auto& uv : {Eigen::Vector2d(0, 0), Eigen::Vector2d(K.width, 0),
                         Eigen::Vector2d(K.width, K.height), Eigen::Vector2d(0, K.height)}) {
    const Eigen::Vector3d d = rayThrough(pose, K, uv.x(), uv.y());
    EXPECT_LT(d.z(), 0.0) << "an image corner does not look down at the table";
    const double t = -o.z() / d.z();
    quad.emplace_back(o.x() + t * d.x(), o.y() + t * d.y());
  }
  auto inside = [&](const Eigen::Vector2d& p) {
    int sign = 0;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector2d a = quad[k], b = quad[(k + 1) % 4];
      const double cross = (b - a).x() * (p - a).y() - (b - a).y() * (p - a).x();
      const int s = cross > 0 ? 1 : -1;
      if (sign != 0 && s != sign) return false;
      sign = s;
    }
    return true;
  };
  const double c = g.cell_size_m;
  std::vector<int> out;
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      bool in = inside(Eigen::Vector2d((x + 0.5) * c, (y + 0.5) * c));
      if (whole_cell)
        for (int k = 0; k < 4 && in; ++k)
          in = inside(Eigen::Vector2d((x + (k & 1)) * c, (y + (k >> 1)) * c));
      if (in) out.push_back(g.index(Cell2{x, y}));
    }
  return out;
}

// What a ray meets first among the occupied voxels (the table does not count).
struct Hit {
  int voxel = -1;
  int face = -1;  // 2 * axis + (entered through the low face ? 0 : 1)
  Eigen::Vector3d point;
};

class BoxCaster {
 public:
  BoxCaster(const Scene& scene, const ObjectLibrary& lib)
      : grid_(scene.grid), truth_(scene.groundTruth3D(lib)) {
    for (int i = 0; i < truth_.size(); ++i)
      if (truth_[i] != CellValue::kEmpty) occupied_.push_back(i);
  }
  CellValue value(int voxel) const { return truth_[voxel]; }
  const std::vector<int>& occupied() const { return occupied_; }

  Hit cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const {
    Hit best;
    double best_t = std::numeric_limits<double>::infinity();
    const double c = grid_.cell_size_m;
    for (int v : occupied_) {
      const Cell3 cell = grid_.cell3(v);
      const double lo[3] = {cell.x * c, cell.y * c, cell.z * c};
      double t_in = -std::numeric_limits<double>::infinity(), t_out = -t_in;
      int axis_in = -1;
      bool miss = false;
      for (int k = 0; k < 3 && !miss; ++k) {
        if (std::abs(d[k]) < 1e-15) {
          miss = o[k] < lo[k] || o[k] > lo[k] + c;
          continue;
        }
        double t0 = (lo[k] - o[k]) / d[k], t1 = (lo[k] + c - o[k]) / d[k];
        if (t0 > t1) std::swap(t0, t1);
        if (t0 > t_in) {
          t_in = t0;
          axis_in = k;
        }
        t_out = std::min(t_out, t1);
        miss = t_in > t_out;
      }
      if (miss || axis_in < 0 || !(t_in > 0) || t_in >= best_t) continue;
      best_t = t_in;
      best.voxel = v;
      best.face = 2 * axis_in + (d[axis_in] > 0 ? 0 : 1);
      best.point = o + t_in * d;
    }
    return best;
  }

 private:
  GridSpec grid_;
  Grid3D truth_;
  std::vector<int> occupied_;
};

// The centre of quadrant q of face f of voxel v, and that face's corners.
Eigen::Vector3d faceCorner(const GridSpec& g, int v, int face, double s1, double s2) {
  const Cell3 cell = g.cell3(v);
  const double c = g.cell_size_m;
  const int axis = face / 2, a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
  const double lo[3] = {cell.x * c, cell.y * c, cell.z * c};
  Eigen::Vector3d p;
  p[axis] = lo[axis] + ((face & 1) ? c : 0.0);
  p[a1] = lo[a1] + s1 * c;
  p[a2] = lo[a2] + s2 * c;
  return p;
}

bool toPixel(const Eigen::Isometry3d& pose, const Intrinsics& K, const Eigen::Vector3d& p,
             Eigen::Vector2d* uv) {
  const Eigen::Vector3d q = pose.inverse() * p;
  if (!(q.z() > 0)) return false;
  *uv = Eigen::Vector2d(K.cx + K.fx * q.x() / q.z(), K.cy + K.fy * q.y() / q.z());
  return true;
}

// The target voxels the camera certainly sees, and those it certainly does not, by casting a
// ray through every pixel centre and to every face quadrant's centre. Certainly seen: one face
// whose four quadrant centres are each the first thing their rays meet, land 3 px inside the
// image, whose image covers at least 32 px (twice the visibility rule's 16) and where each
// quadrant is met first by 2 pixel rays at least 4 mm from the face's edges (depth noise and
// the edge rule drop points nearer). Certainly unseen: met first by no pixel ray. Between the
// two (a sliver of a face, an edge) the rules decide and the test does not.
struct TargetVisibility {
  std::vector<int> seen, unseen;
};

TargetVisibility castTargetVisibility(const Scene& scene, const ObjectLibrary& lib,
                                      const Eigen::Isometry3d& pose, const Intrinsics& K) {
  const BoxCaster caster(scene, lib);
  const GridSpec& g = scene.grid;
  const double c = g.cell_size_m;
  const Eigen::Vector3d o = pose.translation();
  std::map<std::pair<int, int>, std::array<int, 4>> clean;  // (voxel, face) -> per quadrant
  std::set<int> met;
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width; ++u) {
      const Hit h = caster.cast(o, rayThrough(pose, K, u + 0.5, v + 0.5));
      if (h.voxel < 0) continue;
      met.insert(h.voxel);
      const Cell3 cell = g.cell3(h.voxel);
      const int axis = h.face / 2, a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
      const double lo[3] = {cell.x * c, cell.y * c, cell.z * c};
      const double f1 = (h.point[a1] - lo[a1]) / c, f2 = (h.point[a2] - lo[a2]) / c;
      const double edge = std::min({f1, 1 - f1, f2, 1 - f2}) * c;
      auto& q = clean[{h.voxel, h.face}];
      if (edge >= 0.004) ++q[(f1 >= 0.5 ? 1 : 0) | (f2 >= 0.5 ? 2 : 0)];
    }
  TargetVisibility out;
  for (int v : caster.occupied()) {
    if (caster.value(v) != CellValue::kObject) continue;
    if (!met.count(v)) {
      out.unseen.push_back(v);
      continue;
    }
    bool seen = false;
    for (int face = 0; face < 6 && !seen; ++face) {
      const auto it = clean.find({v, face});
      if (it == clean.end()) continue;
      bool ok = true;
      for (int q = 0; q < 4 && ok; ++q) {
        const Eigen::Vector3d p =
            faceCorner(g, v, face, (q & 1) ? 0.75 : 0.25, (q & 2) ? 0.75 : 0.25);
        Eigen::Vector2d uv;
        ok = it->second[q] >= 2 && toPixel(pose, K, p, &uv) && uv.x() >= 3 && uv.y() >= 3 &&
             uv.x() <= K.width - 3 && uv.y() <= K.height - 3;
        if (ok) {
          const Hit h = caster.cast(o, p - o);
          ok = h.voxel == v && h.face == face;
        }
      }
      if (!ok) continue;
      double area = 0;  // shoelace over the projected corners
      std::array<Eigen::Vector2d, 4> px;
      const double s[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
      for (int k = 0; k < 4 && ok; ++k) ok = toPixel(pose, K, faceCorner(g, v, face, s[k][0], s[k][1]), &px[k]);
      for (int k = 0; k < 4 && ok; ++k)
        area += px[k].x() * px[(k + 1) % 4].y() - px[(k + 1) % 4].x() * px[k].y();
      seen = ok && std::abs(area) / 2 >= 32.0;
    }
    if (seen) out.seen.push_back(v);
  }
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

TEST(Perception, ReferenceWhiteKeepsAShadowedTableTheTableUnderAnyExposure) {
  // A view of the table, half of it in a cast shadow (ambient light only), a dark grey
  // obstacle and the red target, under a dim exposure with a white-balance shift.
  const sim::SceneColours colours;
  const double lit = 0.6 + 0.4 * 0.9, shadow = 0.6;
  const Eigen::Vector3d gain(0.8 * 1.06, 0.8 * 0.95, 0.8 * 1.0);
  std::vector<uint8_t> image;
  std::vector<PixelClass> want;
  auto add = [&](const Eigen::Vector3f& rgb, double shade, PixelClass cls, int n) {
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k)
        image.push_back(static_cast<uint8_t>(std::lround(255 * std::min(1.0, gain[k] * shade * rgb[k]))));
      want.push_back(cls);
    }
  };
  add(colours.table, lit, PixelClass::kTable, 400);
  add(colours.table, shadow, PixelClass::kTable, 300);
  add(colours.obstacle, lit, PixelClass::kOther, 100);
  add(colours.obstacle, shadow, PixelClass::kOther, 100);
  add(colours.target, lit, PixelClass::kTarget, 50);
  add(colours.target, shadow, PixelClass::kTarget, 50);
  ColourClasses c;
  ASSERT_TRUE(c.normalise_illumination);
  EXPECT_EQ(classifyPixels(image.data(), want.size(), c), want);
  // Without the reference white the shadowed table is as dark as an obstacle.
  c.normalise_illumination = false;
  const std::vector<PixelClass> raw = classifyPixels(image.data(), want.size(), c);
  EXPECT_EQ(std::count(raw.begin() + 400, raw.begin() + 700, PixelClass::kOther), 300);
  // A view with no lit table: the brightest grey is an obstacle, which must not become white.
  c.normalise_illumination = true;
  const std::vector<PixelClass> dark =
      classifyPixels(image.data() + 3 * 700, want.size() - 700, c);
  EXPECT_EQ(std::vector<PixelClass>(dark.begin(), dark.begin() + 200),
            std::vector<PixelClass>(200, PixelClass::kOther));
}

TEST(Perception, BadOptionsAreRefused) {
  PerceptionOptions bad;
  bad.min_points_per_voxel = 0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  SharedOptions bad_rules;
  bad_rules.grid_rules.min_pixels_per_cell = 0;
  EXPECT_THROW(bad_rules.validate(), std::invalid_argument);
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
      if (!sim.moveToCell(cell).success) continue;
      const sim::RgbdFrame f = sim.render();
      const SearchObservation o =
          gridObservation(imageOf(f), f.camera_pose, f.K, on(scene.grid), opt, ObservationKind::kGrid);
      // The cells reported are those the image shows (centre inside the footprint), every cell
      // the image shows whole among them (a reference independent of visibleCells()).
      const auto centres = footprintCells(scene.grid, f.camera_pose, f.K, false);
      const auto whole = footprintCells(scene.grid, f.camera_pose, f.K, true);
      for (int cell : o.cells)
        EXPECT_TRUE(std::binary_search(centres.begin(), centres.end(), cell)) << cell;
      for (int cell : whole)
        EXPECT_TRUE(std::binary_search(o.cells.begin(), o.cells.end(), cell)) << cell;
      EXPECT_FALSE(whole.empty());
      bool seen = false;
      for (size_t i = 0; i < o.cells.size(); ++i) {
        CellValue want = truth[o.cells[i]];
        if (want == CellValue::kBlocked) want = CellValue::kOtherObject;  // dark grey
        seen |= want == CellValue::kObject;
        ++st.cells;
        st.right += o.values[i] == want;
      }
      const bool fired = gridObservation(imageOf(f), f.camera_pose, f.K, on(scene.grid), opt,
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
  // Three seeds of 14 scenes each, not one seed of 42. The pooled share must be at least 0.97:
  // the search's error model assumes 3 % flipped cells (config/ape.yaml error.
  // cell_flip_probability), so perception must not flip more. Over 10 seeds of 14 scenes the
  // share was 0.974 to 0.989 (mean 0.981); each seed must reach 0.96. The binary detector
  // was right in every view of those seeds (precision and recall 1.0): bound 0.95.
  ViewStats all;
  for (uint64_t seed : {17, 29, 41}) {
    const ViewStats st = measureGridAndBinary(14, 12, seed);
    const double share = double(st.right) / std::max(1L, st.cells);
    std::printf("[ measured ] seed %llu: grid cells right %.4f of %ld; binary tp %d fp %d fn %d "
                "tn %d\n",
                static_cast<unsigned long long>(seed), share, st.cells, st.tp, st.fp, st.fn,
                st.tn);
    EXPECT_GE(share, 0.96) << "seed " << seed;
    all.cells += st.cells;
    all.right += st.right;
    all.tp += st.tp;
    all.fp += st.fp;
    all.fn += st.fn;
    all.tn += st.tn;
  }
  ASSERT_GT(all.cells, 5000);
  const double share = double(all.right) / all.cells;
  const double precision = double(all.tp) / std::max(1, all.tp + all.fp);
  const double recall = double(all.tp) / std::max(1, all.tp + all.fn);
  std::printf("[ measured ] grid cells right: %.4f of %ld; binary precision %.3f recall %.3f "
              "(tp %d fp %d fn %d tn %d)\n",
              share, all.cells, precision, recall, all.tp, all.fp, all.fn, all.tn);
  EXPECT_GE(share, 0.97);
  EXPECT_GT(all.tp, 100);
  EXPECT_GE(precision, 0.95);
  EXPECT_GE(recall, 0.95);
}

TEST(Perception, TheRealSensorProfilesGiveAtMostTheErrorRateTheirModelAssumes) {
  // ape_calibrate measured each shipped wrist camera's error rate (cast shadows, exposure and
  // white balance, holes, flying pixels) and wrote what the beliefs assume into the profile:
  // on other scenes (another seed) perception must not flip more cells or voxels than that,
  // beyond this sample's own noise (its 95 % interval must reach down to the assumption).
  const ObjectLibrary lib = library();
  for (const char* name : {"d405", "d435"}) {
    const sim::SensorProfile sensor =
        sim::loadSensorProfileFile(sim::sensorProfilePath(name, kSource));
    ASSERT_GT(sensor.model.cell_flip_probability, 0.0) << name << ": not calibrated";
    CalibrationSpec spec;
    spec.scenes = 28;
    spec.seed = 17;
    const ErrorRates r =
        measureErrorRates(sensor, on(GridSpec()), PerceptionOptions(), lib, kUrdf, spec);
    std::printf("[ measured ] %s: cells wrong %.4f of %ld, voxels wrong %.5f of %ld (assumed "
                "%.3f); binary tp %d fp %d fn %d\n",
                name, r.cellErrorRate(), r.cells, r.voxelErrorRate(), r.voxels,
                sensor.model.cell_flip_probability, r.binary_tp, r.binary_fp, r.binary_fn);
    ASSERT_GT(r.cells, 5000);
    ASSERT_GT(r.voxels, 10000);
    EXPECT_LE(wilsonInterval(r.cells_wrong, r.cells).first, sensor.model.cell_flip_probability)
        << name;
    EXPECT_LE(wilsonInterval(r.voxels_wrong, r.voxels).first, sensor.model.cell_flip_probability)
        << name;
    // And the assumption is no wild overestimate either: within twice the measured rate.
    EXPECT_LE(sensor.model.cell_flip_probability,
              std::max(0.01, 2.0 * std::max(r.cellErrorRate(), r.voxelErrorRate())))
        << name;
    EXPECT_GE(double(r.binary_tp) / std::max(1, r.binary_tp + r.binary_fn), 0.95) << name;
    EXPECT_GE(double(r.binary_tp) / std::max(1, r.binary_tp + r.binary_fp), 0.95) << name;
  }
}

TEST(Calibration, TheModelSectionIsReplacedAndEveryOtherLineKept) {
  const std::string profile =
      "# a comment\nname: x\nmodel:   # old\n  # measured before\n  cell_flip_probability: 0.3\n"
      "colour:\n  noise_sigma: 0.01   # kept\n";
  const std::string block = "model:\n  cell_flip_probability: 0.025\n";
  const std::string out = withModelBlock(profile, block);
  EXPECT_EQ(out,
            "# a comment\nname: x\ncolour:\n  noise_sigma: 0.01   # kept\n" + block);
  EXPECT_EQ(withModelBlock(out, block), out);  // once more: the same
  const sim::SensorProfile p = sim::loadSensorProfileString(out, "test");
  EXPECT_EQ(p.model.cell_flip_probability, 0.025);
  EXPECT_EQ(p.colour.noise_sigma, 0.01);
  // The rule: the upper 95 % bound of the larger rate, rounded up to 0.005, at least 0.01.
  ErrorRates r;
  r.cells = 50000;
  r.cells_wrong = 1000;  // 2.0 %: the bound 2.12 % -> 0.025
  r.voxels = 100000;
  r.voxels_wrong = 10;
  EXPECT_DOUBLE_EQ(assumedFlipProbability(r), 0.025);
  r.cells_wrong = 10;  // both tiny: the floor
  EXPECT_DOUBLE_EQ(assumedFlipProbability(r), 0.01);
}

TEST(Perception, GridObservationOfAKnownSceneIsExactOverIt) {
  const ObjectLibrary lib = library();
  // A flat L at (8, 8): from straight above its centre every footprint cell is right.
  const Scene scene = sceneWith(PlacedObject{"L", 0, Cell2{8, 8}});
  sim::SimOptions so;
  so.start = Cell2{9, 9};
  sim::Simulator sim(kUrdf, so);
  sim.setWorld(sim::worldFromScene(scene, lib));
  const sim::RgbdFrame f = sim.render();
  const SearchObservation o = gridObservation(imageOf(f), f.camera_pose, f.K, on(scene.grid),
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
  so.start = camera;
  so.noise_seed = noise_seed;
  sim::Simulator sim(kUrdf, so);
  sim.setWorld(sim::worldFromScene(scene, lib));
  sim::RgbdFrame f = sim.render();
  PoseObservation o = voxelObservation(cloudOf(f), f.camera_pose, f.K, on(scene.grid),
                                       PerceptionOptions());
  if (frame_out) *frame_out = std::move(f);
  return o;
}

TEST(Perception, CoreVoxelsOfFlatAndUprightLettersAgreeWithARayCast) {
  // Against castTargetVisibility (a ray per pixel against the true voxels as boxes): every
  // target voxel certainly seen is core, none certainly unseen is. Flat letters from above and
  // beside, upright ones from above, from the side and obliquely (two cells off on both axes).
  const ObjectLibrary lib = library();
  const std::vector<VoxelCase> cases = {
      {{"L", 0, {8, 8}}, {9, 9}},     {{"L", 1, {8, 8}}, {11, 9}},  {{"T", 4, {8, 8}}, {9, 8}},
      {{"T", 4, {8, 8}}, {9, 10}},    {{"H", 5, {10, 4}}, {12, 5}}, {{"U", 6, {3, 12}}, {4, 14}},
      {{"Z", 7, {14, 14}}, {13, 15}}, {{"I", 4, {5, 5}}, {5, 7}},
      // upright letters seen obliquely: the camera off the glyph's plane and off its middle
      {{"T", 4, {8, 8}}, {11, 10}},   {{"H", 4, {9, 9}}, {12, 11}}, {{"T", 4, {8, 8}}, {10, 9}},
      {{"L", 5, {8, 8}}, {7, 9}},     {{"H", 4, {9, 9}}, {11, 10}}, {{"U", 7, {9, 9}}, {10, 8}},
      {{"I", 5, {9, 9}}, {10, 10}},   {{"Z", 6, {9, 9}}, {8, 11}}};
  int seen_total = 0, between = 0;
  for (const auto& c : cases) {
    const Scene scene = sceneWith(c.target);
    sim::RgbdFrame f;
    const PoseObservation o = observeScene(scene, lib, c.camera, 3, &f);
    const auto ref = castTargetVisibility(scene, lib, f.camera_pose, f.K);
    const auto core = coreVoxels(o);
    const std::string where = c.target.object + " orientation " +
                              std::to_string(c.target.orientation) + " camera (" +
                              std::to_string(c.camera.x) + "," + std::to_string(c.camera.y) +
                              "): core " + str(core, scene.grid) + "; seen " +
                              str(ref.seen, scene.grid);
    std::printf("[ measured ] %s %d camera (%d,%d): %zu core, %zu certainly seen, %zu unseen\n",
                c.target.object.c_str(), c.target.orientation, c.camera.x, c.camera.y,
                core.size(), ref.seen.size(), ref.unseen.size());
    for (int v : ref.seen)
      EXPECT_TRUE(std::binary_search(core.begin(), core.end(), v))
          << where << ": certainly seen but not core: " << str({v}, scene.grid);
    for (int v : ref.unseen)
      EXPECT_FALSE(std::binary_search(core.begin(), core.end(), v))
          << where << ": met by no pixel ray but core: " << str({v}, scene.grid);
    seen_total += static_cast<int>(ref.seen.size());
    between += static_cast<int>(core.size()) - static_cast<int>(ref.seen.size());
    // Every voxel reported empty is truly empty.
    const Grid3D truth = scene.groundTruth3D(lib);
    for (size_t i = 0; i < o.voxels.size(); ++i)
      if (o.values[i] == CellValue::kEmpty) {
        EXPECT_EQ(truth[o.voxels[i]], CellValue::kEmpty);
      }
  }
  std::printf("[ measured ] %d target voxels certainly seen, all core; %d core voxels the ray "
              "cast leaves to the rules\n", seen_total, between);
  // The reference decides enough to matter (29 voxels today; a broken caster decides none).
  EXPECT_GE(seen_total, 20);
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

// The residual of a recovered offset, at a point near the objects: millimetres and degrees.
std::pair<double, double> residualOf(const Eigen::Isometry3d& applied, const IcpResult& r) {
  const Eigen::Isometry3d residual = r.correction * applied;  // identity when recovered
  const Eigen::Vector3d probe(0.2, 0.2, 0.02);
  return {1e3 * (residual * probe - probe).norm(),
          Eigen::AngleAxisd(residual.linear()).angle() * 180 / M_PI};
}

// ICP must take out at least half of the applied 4 mm / 3 deg offset, well inside the
// pipeline's tolerance (5 mm, 2.9 deg). Over 10 noise seeds of the rendered views the worst
// residual was 1.17 mm and 0.72 deg (the former bounds, 1 mm and 0.5 deg, held for the one
// seed they were set on, and failed on 9 of the 10): bounds 2 mm and 1.5 deg.
void expectRecovers(const Eigen::Isometry3d& applied, const IcpResult& r, const std::string& what,
                    std::pair<double, double>* worst) {
  ASSERT_TRUE(r.converged) << what;
  const auto [mm, deg] = residualOf(applied, r);
  std::printf("[ measured ] %s: ICP residual %.3f mm, %.3f deg (%d iterations)\n", what.c_str(),
              mm, deg, r.iterations);
  EXPECT_LT(mm, 2.0) << what;
  EXPECT_LT(deg, 1.5) << what;
  worst->first = std::max(worst->first, mm);
  worst->second = std::max(worst->second, deg);
}

TEST(Perception, IcpRecoversAKnownOffsetOfTheModelCloud) {
  const ObjectLibrary lib = library();
  const double c = 0.02;
  std::pair<double, double> worst{0, 0};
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
    expectRecovers(T, refineByIcp(truth, model, 200), p.object + " synthetic", &worst);
    // Rendered: the target's points of five noisy views (1 mm depth noise), as the pose phase
    // accumulates them; several noise seeds. The ideal camera has no flying pixels, and the
    // faces it sees at a grazing angle (which a stereo camera would not return) are exact:
    // no filter.
    PerceptionOptions ideal;
    ideal.flying_pixel_max_incidence_deg = 0.0;
    const Scene scene = sceneWith(p);
    for (uint64_t noise_seed : {1, 2, 7, 8}) {  // 7, 8: the worst of the 10
      sim::SimOptions so;
      so.start = Cell2{10, 10};
      so.noise_seed = noise_seed;
      sim::Simulator sim(kUrdf, so);
      sim.setWorld(sim::worldFromScene(scene, lib));
      std::vector<Eigen::Vector3d> observed;
      for (Cell2 cam : {Cell2{10, 10}, Cell2{12, 10}, Cell2{12, 12}, Cell2{10, 12}, Cell2{8, 10}}) {
        ASSERT_TRUE(sim.moveToCell(cam).success);
        const sim::RgbdFrame f = sim.render();
        const auto pts = targetPoints(cloudOf(f), f.camera_pose, f.K, ideal);
        observed.insert(observed.end(), pts.begin(), pts.end());
      }
      ASSERT_GT(observed.size(), 500u);
      const IcpResult r = refineByIcp(downsample(observed, 0.002), model, 200);
      expectRecovers(T, r, p.object + " rendered, noise seed " + std::to_string(noise_seed),
                     &worst);
    }
  }
  std::printf("[ measured ] worst ICP residual %.3f mm, %.3f deg\n", worst.first, worst.second);
}

// Off the grid: an L half a cell off and turned 30 deg, a T turned 61 deg (its cells look
// like the T turned 180), seen from five views. From the nearest hypothesis by its cells, the
// basin's starts all round find the pose within 1.5 mm and 1.5 deg; one start and the narrow
// gates (the paper's grid-aligned setting) keep the hypothesis, off by the turn.
TEST(Perception, TheBasinOfTheEstimateReachesAnObjectBetweenTheHypotheses) {
  const ObjectLibrary lib = library();
  const double c = 0.02;
  struct Case {
    PlacedObject truth, hypothesis;
  };
  const std::vector<Case> cases = {
      {placeOffGrid("L", Placement::kFlat, OffGridPose{10.5, 10.5, 30.0 * M_PI / 180.0}, lib),
       PlacedObject{"L", 0, Cell2{9, 9}, std::nullopt}},
      {placeOffGrid("T", Placement::kFlat, OffGridPose{10.2, 10.3, 61.0 * M_PI / 180.0}, lib),
       PlacedObject{"T", 2, Cell2{9, 9}, std::nullopt}}};
  for (const Case& k : cases) {
    const auto sim = simulatorOver(sceneWith(k.truth), lib, Cell2{10, 10});
    std::vector<Eigen::Vector3d> observed;
    for (Cell2 cam : {Cell2{10, 10}, Cell2{12, 10}, Cell2{12, 12}, Cell2{10, 12}, Cell2{8, 10}}) {
      ASSERT_TRUE(sim->moveToCell(cam).success);
      const sim::RgbdFrame f = sim->render();
      const auto pts = targetPoints(cloudOf(f), f.camera_pose, f.K, PerceptionOptions());
      observed.insert(observed.end(), pts.begin(), pts.end());
    }
    const IcpOptions wide;  // the package's default: the basin all round
    const RefinedPose r = refineEstimate(k.hypothesis, lib, c, observed, wide);
    const PoseError e = poseError(r.pose, k.truth, lib, c);
    std::printf("[ measured ] %s off the grid: %.2f mm, %.2f deg from a start turned %.0f deg\n",
                k.truth.object.c_str(), 1e3 * e.translation_m, e.rotation_rad * 180 / M_PI,
                r.start_deg);
    EXPECT_TRUE(r.corrected) << k.truth.object;
    EXPECT_LE(e.translation_m, 0.0015) << k.truth.object;
    EXPECT_LE(e.rotation_rad, 1.5 * M_PI / 180.0) << k.truth.object;
    IcpOptions narrow = wide;
    narrow.basin_deg = 0.0;
    narrow.basin_m = 0.0;
    const PoseError n = poseError(refineEstimate(k.hypothesis, lib, c, observed, narrow).pose,
                                  k.truth, lib, c);
    EXPECT_GT(n.rotation_rad, 10.0 * M_PI / 180.0) << k.truth.object;
  }
}

// A shift along the table and a turn about the vertical, about `about`.
Eigen::Isometry3d onTable(double dx_mm, double dy_mm, double yaw_deg,
                          const Eigen::Vector3d& about) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() =
      Eigen::AngleAxisd(yaw_deg * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = about - T.linear() * about + Eigen::Vector3d(dx_mm, dy_mm, 0.0) * 1e-3;
  return T;
}

TEST(Perception, PlanarIcpMovesTheObjectAlongTheTableOnly) {
  // The model off the truth by 2.4 mm, -3.2 mm and 3 deg of yaw: the planar ICP takes it out,
  // and its correction never lifts or tilts the object. With the observed points lifted by
  // 3 mm and tilted by a degree (what a hand-eye error does to them) the free ICP follows
  // them off the table; the planar one keeps the object on it and still finds x, y and yaw.
  const ObjectLibrary lib = library();
  const double c = 0.02;
  for (const PlacedObject& p : {PlacedObject{"L", 1, {9, 9}}, PlacedObject{"T", 4, {9, 9}}}) {
    const auto voxels = p.voxels(lib);
    const auto truth = modelCloud(voxels, c, 13);
    Eigen::Vector3d mid = Eigen::Vector3d::Zero();
    for (const auto& q : truth) mid += q;
    mid /= truth.size();
    const Eigen::Isometry3d T = onTable(2.4, -3.2, 3.0, mid);
    std::vector<Eigen::Vector3d> model;
    for (const auto& q : modelCloud(voxels, c, IcpOptions().model_samples_per_edge))
      model.push_back(T * q);
    Eigen::Isometry3d lift = Eigen::Isometry3d::Identity();
    lift.linear() = Eigen::AngleAxisd(M_PI / 180, Eigen::Vector3d::UnitX()).toRotationMatrix();
    lift.translation() = mid - lift.linear() * mid + Eigen::Vector3d(0, 0, 0.003);
    std::vector<Eigen::Vector3d> lifted;
    for (const auto& q : truth) lifted.push_back(lift * q);
    for (const bool lifted_points : {false, true}) {
      const std::string what = p.object + (lifted_points ? ", lifted points" : "");
      const auto& observed = lifted_points ? lifted : truth;
      const IcpResult planar = refineByIcp(observed, model, 200, 0.01, true);
      ASSERT_TRUE(planar.converged) << what;
      EXPECT_NEAR(planar.correction.translation().z(), 0.0, 1e-9) << what;
      EXPECT_NEAR(planar.correction.linear()(2, 2), 1.0, 1e-9) << what;  // about the vertical
      // What it recovers, at the object's middle (the lift moves that point 3 mm up only).
      const Eigen::Isometry3d residual = planar.correction * T;
      const double mm = 1e3 * (residual * mid - mid).norm();
      const double deg = Eigen::AngleAxisd(residual.linear()).angle() * 180 / M_PI;
      std::printf("[ measured ] %s: planar ICP residual %.3f mm, %.3f deg (%d iterations)\n",
                  what.c_str(), mm, deg, planar.iterations);
      EXPECT_LT(mm, lifted_points ? 1.0 : 0.3) << what;
      EXPECT_LT(deg, lifted_points ? 0.5 : 0.2) << what;
      const IcpResult free = refineByIcp(observed, model, 200, 0.01, false);
      ASSERT_TRUE(free.converged) << what;
      const double free_lift_mm = 1e3 * ((free.correction * T) * mid - mid).z();
      if (lifted_points)
        EXPECT_GT(free_lift_mm, 2.0) << what << ": the free ICP follows the points up";
      else
        EXPECT_NEAR(free_lift_mm, 0.0, 0.3) << what;
    }
  }
}

TEST(Perception, TheSensorsGeometryInTheVisibilityPredictsWhatAStereoCameraReturns) {
  // An upright J of test/data/tall_letters.yaml (five cubes tall) under the D435 from the
  // reference height: its top is inside the sensor's minimum range, and the faces turned away
  // from its second imager (5 cm along +x) lie in the stereo shadow. Over views around it,
  // the voxels the model holds visible with the sensor's geometry (adoptSensorModel) are
  // those the camera returns as object far more often than without it, and the camera
  // returns none that the model holds hidden.
  const ObjectLibrary lib = ObjectLibrary::loadFile(kSource + "/test/data/tall_letters.yaml");
  const sim::SensorProfile d435 =
      sim::loadSensorProfileFile(sim::sensorProfilePath("d435", kSource));
  int missing_ideal = 0, missing_sensor = 0, unexpected = 0, returned = 0;
  for (const int orientation : {4, 5, 6, 7}) {
    const PlacedObject truth{"J", orientation, Cell2{9, 9}};
    const Scene scene = sceneWith(truth);
    SharedOptions ideal;
    ideal.grid = scene.grid;
    SharedOptions sensor = ideal;
    sim::adoptSensorModel(d435, &sensor);
    EXPECT_EQ(sensor.visibility.min_depth_m, d435.depth.min_range_m);
    EXPECT_EQ(sensor.visibility.stereo_baseline_m, d435.depth.baseline_m);
    std::vector<int> object;
    for (const Cell3& c : truth.voxels(lib)) object.push_back(scene.grid.index(c));
    std::sort(object.begin(), object.end());
    sim::SimOptions so;
    so.start = Cell2{9, 9};
    so.sensor = d435;
    so.noise_seed = static_cast<uint64_t>(100 + orientation);
    sim::Simulator sim(kUrdf, so);
    sim.setWorld(sim::worldFromScene(scene, lib));
    for (int dx = -3; dx <= 3; dx += 2)
      for (int dy = -3; dy <= 3; dy += 2) {
        ASSERT_TRUE(sim.moveToCell(Cell2{10 + dx, 10 + dy}).success);
        const sim::RgbdFrame f = sim.render();
        const PoseObservation o =
            voxelObservation(cloudOf(f), f.camera_pose, f.K, sensor, PerceptionOptions());
        std::set<int> reported;
        for (size_t i = 0; i < o.voxels.size(); ++i)
          if (o.values[i] == CellValue::kObject) reported.insert(o.voxels[i]);
        returned += static_cast<int>(reported.size());
        auto predicted = [&](const SharedOptions& shared) {
          return visibleVoxels(shared.grid, f.camera_pose, f.K, object, object,
                               shared.visibility);
        };
        auto notReported = [&](const std::vector<int>& voxels) {
          return static_cast<int>(std::count_if(voxels.begin(), voxels.end(),
                                                [&](int v) { return !reported.count(v); }));
        };
        const std::vector<int> with_sensor = predicted(sensor);
        missing_ideal += notReported(predicted(ideal));
        missing_sensor += notReported(with_sensor);
        for (int v : reported)
          unexpected += !std::binary_search(with_sensor.begin(), with_sensor.end(), v);
      }
  }
  std::printf("[ measured ] %d object voxels returned; predicted but not returned: %d without "
              "the sensor's geometry, %d with it; returned but predicted hidden: %d\n",
              returned, missing_ideal, missing_sensor, unexpected);
  // Measured (noise seeds 4 to 7, and 104 to 107): 30 and 30 returned, 55 and 54 against 28
  // and 27 predicted but not returned, 1 and 0 returned though predicted hidden.
  EXPECT_GT(returned, 20);
  EXPECT_LT(3 * missing_sensor, 2 * missing_ideal);
  EXPECT_LE(unexpected, returned / 10);
}

TEST(Perception, TheTablesTargetColouredPointsAreLeftOutOfTheFit) {
  // An upright J five cubes tall under the D435, whose colour image is registered 1.5 px off
  // its depth: beside the letter's top edge some pixels take the letter's colour while their
  // depth passed the edge and reached the table up to a centimetre beyond. Unfiltered, such
  // points lie on the table and millimetres off every face of the letter; with
  // min_point_height_m none is on the table, and the letter's own points stay.
  const ObjectLibrary lib = ObjectLibrary::loadFile(kSource + "/test/data/tall_letters.yaml");
  const PlacedObject truth{"J", 6, Cell2{8, 8}};
  const Scene scene = sceneWith(truth);
  sim::SimOptions so;
  so.start = Cell2{9, 8};
  so.sensor = sim::loadSensorProfileFile(sim::sensorProfilePath("d435", kSource));
  sim::Simulator sim(kUrdf, so);
  sim.setWorld(sim::worldFromScene(scene, lib));
  const auto model = modelCloud(truth.voxels(lib), scene.grid.cell_size_m, 20);
  PerceptionOptions off;
  off.min_point_height_m = 0.0;
  int table_off = 0, far_off = 0, kept_total = 0, all_total = 0, table_kept = 0;
  // Over the letter's row: rays past its top edges reach the table about a centimetre away.
  for (Cell2 cam : {Cell2{7, 8}, Cell2{8, 8}, Cell2{9, 8}, Cell2{10, 8}, Cell2{11, 8}}) {
    ASSERT_TRUE(sim.moveToCell(cam).success);
    const sim::RgbdFrame f = sim.render();
    const auto all = targetPoints(cloudOf(f), f.camera_pose, f.K, off);
    const auto kept = targetPoints(cloudOf(f), f.camera_pose, f.K, PerceptionOptions());
    for (const auto& p : all)
      if (p.z() < 0.003) {
        ++table_off;
        far_off += fitQuality({p}, model, 0.005).inlier_fraction == 0.0;
      }
    for (const auto& p : kept) table_kept += p.z() < 0.003;
    all_total += static_cast<int>(all.size());
    kept_total += static_cast<int>(kept.size());
  }
  std::printf("[ measured ] target points: %d unfiltered, %d on the table (%d of them more than "
              "5 mm off the letter); %d kept\n",
              all_total, table_off, far_off, kept_total);
  EXPECT_GT(far_off, 0);
  EXPECT_EQ(table_kept, 0);
  EXPECT_GE(kept_total, all_total - table_off - all_total / 20);
}

TEST(Perception, FlyingPixelsAreLeftOutOfTheFittedPoints) {
  // A stereo camera (d405) beside an upright T: its mixed depths at the letter's outline
  // float between the letter and the table, up to 10 cm below its top. Without the filter
  // some target points lie far off every face of the letter; with it none do, and most
  // points stay.
  const ObjectLibrary lib = library();
  const PlacedObject truth{"T", 4, Cell2{8, 8}};
  const Scene scene = sceneWith(truth);
  sim::SensorProfile d405 = sim::loadSensorProfileFile(sim::sensorProfilePath("d405", kSource));
  d405.depth.flying_pixel_probability = 1.0;  // every edge pixel mixed
  const sim::RgbdFrame f = simulatorOver(scene, lib, Cell2{10, 6}, d405)->render();
  const auto model = modelCloud(truth.voxels(lib), scene.grid.cell_size_m, 20);
  auto offFaces = [&](const std::vector<Eigen::Vector3d>& pts) {
    return fitQuality(pts, model, 0.002).inlier_fraction;
  };
  PerceptionOptions off;
  off.flying_pixel_max_incidence_deg = 0.0;
  const auto all = targetPoints(cloudOf(f), f.camera_pose, f.K, off);
  const auto kept = targetPoints(cloudOf(f), f.camera_pose, f.K, PerceptionOptions());
  std::printf("[ measured ] target points within 2 mm of the letter: %.3f of %zu unfiltered, "
              "%.3f of %zu filtered\n",
              offFaces(all), all.size(), offFaces(kept), kept.size());
  EXPECT_LT(offFaces(all), 0.95);
  EXPECT_GE(offFaces(kept), 0.99);
  EXPECT_GT(kept.size(), all.size() / 2);
  // An unorganised cloud has no neighbours: nothing is flagged.
  EXPECT_TRUE(flyingPixels(CloudView{f.points.data(), f.point_rgb.data(), 10}, f.K, 80.0).empty());
}

TEST(Perception, TheFlyingPixelFilterKeepsTheObjectsOutline) {
  // The ideal camera over a flat letter: no pixel of its top face lies behind a depth step,
  // so the filter flags none of them, the outline included (it fixes the fitted yaw); the
  // table's pixels behind its edges are flagged.
  const ObjectLibrary lib = library();
  const PlacedObject truth{"L", 1, Cell2{9, 9}};
  const sim::RgbdFrame f = simulatorOver(sceneWith(truth), lib, Cell2{10, 10})->render();
  const std::vector<bool> flagged = flyingPixels(cloudOf(f), f.K, 80.0);
  ASSERT_EQ(flagged.size(), f.points.size());
  int top = 0, top_flagged = 0, table_flagged = 0;
  for (size_t i = 0; i < flagged.size(); ++i) {
    const Eigen::Vector3d p = f.camera_pose * f.points[i].cast<double>();
    if (!p.allFinite()) continue;
    if (p.z() > 0.019) {
      ++top;
      top_flagged += flagged[i];
    } else {
      table_flagged += flagged[i];
    }
  }
  EXPECT_GT(top, 100);
  EXPECT_EQ(top_flagged, 0);
  EXPECT_GT(table_flagged, 0);
}

// The reference: every point, nearest first, then the lowest index; none beyond the radius.
ape::perception::NearestPoints::Match bruteNearest(const std::vector<Eigen::Vector3f>& pts,
                                                   const Eigen::Vector3f& q, float radius) {
  ape::perception::NearestPoints::Match best;
  float best2 = std::numeric_limits<float>::infinity();
  for (size_t i = 0; i < pts.size(); ++i) {
    if (!pts[i].allFinite()) continue;
    const float d2 = (pts[i] - q).squaredNorm();
    if (d2 < best2) {
      best2 = d2;
      best.index = static_cast<int>(i);
    }
  }
  if (best.index < 0 || best2 > radius * radius) return {};
  best.squared_distance = best2;
  return best;
}

TEST(NearestPoints, AgreesWithABruteForceSearchInsideOutsideAndBeyondTheRadius) {
  ape::Rng rng(7);
  for (const float radius : {0.002f, 0.01f, 0.05f}) {
    std::vector<Eigen::Vector3f> pts;
    for (int i = 0; i < 1500; ++i)  // a 6 x 4 x 2 cm box, and a lattice with exact ties
      pts.emplace_back(0.06f * static_cast<float>(rng.uniform01()), 0.04f * static_cast<float>(rng.uniform01()), 0.02f * static_cast<float>(rng.uniform01()));
    for (int i = 0; i < 10; ++i)
      for (int j = 0; j < 10; ++j) pts.emplace_back(0.001f * i, 0.001f * j, 0.0f);
    pts.emplace_back(0.001f, 0.001f, 0.0f);  // a duplicate: the lower index wins
    pts.emplace_back(std::nanf(""), 0.0f, 0.0f);
    pts.emplace_back(std::numeric_limits<float>::infinity(), 0.0f, 0.0f);
    const ape::perception::NearestPoints grid(pts, radius);
    EXPECT_EQ(grid.size(), pts.size() - 2);
    int matched = 0, unmatched = 0;
    for (int k = 0; k < 3000; ++k) {
      // From well inside the box to 10 cm outside it, and lattice points exactly.
      Eigen::Vector3f q(0.26f * static_cast<float>(rng.uniform01()) - 0.1f, 0.24f * static_cast<float>(rng.uniform01()) - 0.1f,
                        0.22f * static_cast<float>(rng.uniform01()) - 0.1f);
      if (k % 10 == 0) q = Eigen::Vector3f(0.001f * (k % 7), 0.001f * (k % 9), 0.0f);
      if (k % 10 == 1) q = pts[rng.uniformInt(1500)] + Eigen::Vector3f(1e-4f, -2e-4f, 3e-4f);
      const auto got = grid.nearest(q);
      const auto want = bruteNearest(pts, q, radius);
      ASSERT_EQ(got.index, want.index) << "query " << q.transpose() << " radius " << radius;
      if (want.index >= 0) {
        EXPECT_EQ(got.squared_distance, want.squared_distance);
      }
      (want.index >= 0 ? matched : unmatched)++;
    }
    EXPECT_GT(matched, 300);  // both cases are exercised at every radius
    EXPECT_GT(unmatched, 300);
  }
}

TEST(NearestPoints, SparseEmptyAndBadInputs) {
  // Points 100 m apart with a 1 mm radius: the grid coarsens instead of growing.
  const std::vector<Eigen::Vector3f> far{{0, 0, 0}, {100, 0, 0}, {0, 100, 50}};
  const ape::perception::NearestPoints sparse(far, 0.001f);
  EXPECT_EQ(sparse.nearest({100.0005f, 0, 0}).index, 1);
  EXPECT_EQ(sparse.nearest({50, 50, 25}).index, -1);
  // Queries and sets at the ends of the float range: no overflow, no match, no UB.
  EXPECT_EQ(sparse.nearest({3e38f, -3e38f, 1e30f}).index, -1);
  const ape::perception::NearestPoints huge({{-3e38f, 0, 0}, {3e38f, 0, 0}}, 1.0f);
  EXPECT_EQ(huge.nearest({3e38f, 0, 0}).index, 1);
  EXPECT_EQ(huge.nearest({0, 0, 0}).index, -1);
  const ape::perception::NearestPoints empty({}, 0.01f);
  EXPECT_EQ(empty.nearest({0, 0, 0}).index, -1);
  const ape::perception::NearestPoints one({{1, 2, 3}}, 0.01f);
  EXPECT_EQ(one.nearest({1, 2, 3.005f}).index, 0);
  EXPECT_EQ(one.nearest({std::nanf(""), 2, 3}).index, -1);
  for (float bad : {0.0f, -1.0f, std::nanf(""), std::numeric_limits<float>::infinity()})
    EXPECT_THROW(ape::perception::NearestPoints(far, bad), std::invalid_argument);
}

TEST(Perception, IcpWithTooFewPointsReturnsTheIdentity) {
  const IcpResult r = refineByIcp({}, modelCloud({Cell3{0, 0, 0}}, 0.02));
  EXPECT_FALSE(r.converged);
  EXPECT_TRUE(r.correction.isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_THROW(refineByIcp({}, {}, 0), std::invalid_argument);
}

// ---------------------------------------------------------------- bad input

// What a cloud with points lost (every tenth NaN, every seventh far off the grid) must still
// give: no core voxel the clean frame did not have, at least kMinCoreKept of the clean frame's
// core voxels and kMinDecidedKept of its decided voxels (core, empty or other object) -- an
// observation that returned nothing would pass the first condition alone. Measured over the
// 16 scenes and cameras of CoreVoxelsOfFlatAndUprightLettersAgreeWithARayCast with 3 to 7 core
// voxels: every core voxel kept in each; decided voxels kept 73 % to 84 % with NaN holes
// (84 % in the scene below, the same for 20 noise seeds), 95 % to 100 % with far points.
constexpr double kMinCoreKept = 0.75;
constexpr double kMinDecidedKept = 0.6;

void expectKeepsTheCleanObservation(const PoseObservation& clean, const PoseObservation& damaged,
                                    const GridSpec& g, const std::string& what) {
  const auto clean_core = coreVoxels(clean), core = coreVoxels(damaged);
  ASSERT_GE(clean_core.size(), 3u) << "the clean frame shows too little to compare with";
  size_t kept = 0;
  for (int v : core) {
    const bool in_clean = std::binary_search(clean_core.begin(), clean_core.end(), v);
    EXPECT_TRUE(in_clean) << what << ": core but not in the clean frame: " << str({v}, g);
    kept += in_clean;
  }
  std::set<int> clean_decided(clean.voxels.begin(), clean.voxels.end());
  size_t decided = 0;
  for (int v : damaged.voxels) decided += clean_decided.count(v);
  std::printf("[ measured ] %s: %zu of %zu core voxels kept, %zu of %zu decided voxels\n",
              what.c_str(), kept, clean_core.size(), decided, clean_decided.size());
  EXPECT_GE(static_cast<double>(kept), kMinCoreKept * static_cast<double>(clean_core.size()))
      << what << ": core " << str(core, g) << "; clean " << str(clean_core, g);
  EXPECT_GE(static_cast<double>(decided),
            kMinDecidedKept * static_cast<double>(clean_decided.size()))
      << what;
  EXPECT_EQ(damaged.voxels.size(), damaged.values.size()) << what;
}

TEST(Perception, BadImagesAreRefusedAndNanPointsSkipped) {
  const ObjectLibrary lib = library();
  const Scene scene = sceneWith(PlacedObject{"L", 0, Cell2{8, 8}});
  sim::RgbdFrame f;
  const PoseObservation clean = observeScene(scene, lib, Cell2{9, 9}, 4, &f);
  const PerceptionOptions opt;
  // Wrong size, null data.
  RgbImageView small{32, 32, f.rgb.data()};
  EXPECT_THROW(gridObservation(small, f.camera_pose, f.K, on(scene.grid), opt, ObservationKind::kGrid),
               std::invalid_argument);
  EXPECT_THROW(gridObservation(RgbImageView{64, 64, nullptr}, f.camera_pose, f.K, on(scene.grid), opt,
                               ObservationKind::kBinary),
               std::invalid_argument);
  EXPECT_THROW(voxelObservation(CloudView{nullptr, nullptr, 10}, f.camera_pose, f.K, on(scene.grid), opt),
               std::invalid_argument);
  Intrinsics bad_k = f.K;
  bad_k.fx = 0;
  EXPECT_THROW(gridObservation(imageOf(f), f.camera_pose, bad_k, on(scene.grid), opt,
                               ObservationKind::kGrid),
               std::invalid_argument);
  // An empty cloud and an all-NaN cloud: nothing seen, nothing reported.
  EXPECT_TRUE(voxelObservation(CloudView{}, f.camera_pose, f.K, on(scene.grid), opt).voxels.empty());
  std::vector<Eigen::Vector3f> nan(f.points.size(),
                                   Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  const PoseObservation none =
      voxelObservation(CloudView{nan.data(), f.point_rgb.data(), nan.size()}, f.camera_pose, f.K,
                       on(scene.grid), opt);
  EXPECT_TRUE(none.voxels.empty());
  EXPECT_TRUE(targetPoints(CloudView{nan.data(), f.point_rgb.data(), nan.size()}, f.camera_pose,
                           f.K, opt)
                  .empty());
  // Every tenth point lost: no crash, no voxel called object that the clean frame did not call
  // object, and what the other nine tenths show is still seen (within the tolerances above).
  std::vector<Eigen::Vector3f> holes = f.points;
  for (size_t i = 0; i < holes.size(); i += 10) holes[i].x() = std::numeric_limits<float>::quiet_NaN();
  const PoseObservation holed =
      voxelObservation(CloudView{holes.data(), f.point_rgb.data(), holes.size()}, f.camera_pose,
                       f.K, on(scene.grid), opt);
  expectKeepsTheCleanObservation(clean, holed, scene.grid, "every tenth point NaN");
}

// Found by fuzz_cloud (test/fuzz/): a finite point far off the grid (1e30 m, a broken
// driver) overflowed the plane index (std::lround) and the voxel indices: undefined
// behaviour, which the sanitizer build reports. Such points lie on no voxel: skipped.
TEST(Perception, FarFinitePointsAreSkipped) {
  const ObjectLibrary lib = library();
  const Scene scene = sceneWith(PlacedObject{"L", 0, Cell2{8, 8}});
  sim::RgbdFrame f;
  const PoseObservation clean = observeScene(scene, lib, Cell2{9, 9}, 4, &f);
  const PerceptionOptions opt;
  std::vector<Eigen::Vector3f> far = f.points;
  const float scales[] = {1e30f, 1e20f, 3e9f, -1e30f};
  for (size_t i = 0; i < far.size(); i += 7) far[i] *= scales[(i / 7) % 4];
  far[1] = Eigen::Vector3f(std::numeric_limits<float>::max(), 0.0f, 1.0f);
  far[2] = Eigen::Vector3f(0.0f, -std::numeric_limits<float>::max(), 1e-30f);
  for (const bool organised : {true, false}) {
    const size_t n = organised ? far.size() : far.size() - 1;  // unorganised: one point less
    const PoseObservation o =
        voxelObservation(CloudView{far.data(), f.point_rgb.data(), n}, f.camera_pose, f.K,
                         on(scene.grid), opt);
    // The far points lie on no voxel; the other six sevenths still show what they showed.
    expectKeepsTheCleanObservation(clean, o, scene.grid,
                                   organised ? "far points, organised" : "far points, unorganised");
  }
}

}  // namespace
}  // namespace perception
}  // namespace ape
