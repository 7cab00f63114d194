#include "calibration.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "active_pose_estimation/core/rng.h"
#include "active_pose_estimation/core/scene.h"
#include "active_pose_estimation/search/grid_world.h"
#include "active_pose_estimation/sim/scene_world.h"
#include "active_pose_estimation/sim/simulator.h"

namespace ape {

ErrorRates measureErrorRates(const sim::SensorProfile& sensor, const SharedOptions& shared,
                             const perception::PerceptionOptions& perception,
                             const ObjectLibrary& lib, const std::string& urdf_path,
                             const CalibrationSpec& spec) {
  if (spec.scenes < 1 || spec.views_per_scene < 1)
    throw std::invalid_argument("calibration: scenes and views per scene must be >= 1");
  const GridSpec& grid = shared.grid;
  sim::SimOptions so;
  so.grid = grid;
  so.camera = shared.camera;
  so.sensor = sensor;
  sim::Simulator sim(urdf_path, so);
  Rng rng(spec.seed);
  ErrorRates st;
  // The grid observations' reference: the grid world's noiseless ray cast of the same boxes
  // from the same pose (every pixel's ray, the same cell rules), so that what is counted is
  // what the sensor adds, not what the models predict anyway (a tall object's cells beyond
  // its footprint, a cell behind a distractor, a tilted view's parallax).
  SharedOptions exact = shared;
  exact.error.cell_flip_probability = 0.0;
  const auto names = lib.names();
  for (int s = 0; s < spec.scenes; ++s) {
    RandomSceneSpec rs;
    rs.grid = grid;
    rs.object = names[s % names.size()];
    rs.placement = PlacementSet::kAny;
    rs.distractor_objects = {names[rng.uniformInt(names.size())],
                             names[rng.uniformInt(names.size())]};
    rs.num_obstacles = 1;
    const Scene scene = randomScene(rs, lib, Rng::derive(spec.seed, s));
    sim.setWorld(sim::worldFromScene(scene, lib));
    sim.camera().reseed(Rng::derive(spec.seed, 1000 + static_cast<uint64_t>(s)));
    const GridWorld reference(scene, lib, exact, ObservationKind::kGrid, 1);
    const GridWorld binary_reference(scene, lib, exact, ObservationKind::kBinary, 1);
    const Grid3D truth3 = scene.groundTruth3D(lib);
    const auto fp = scene.target.footprint(lib);
    for (int k = 0; k < spec.views_per_scene; ++k) {
      Cell2 cell{static_cast<int>(rng.uniformInt(grid.width)),
                 static_cast<int>(rng.uniformInt(grid.height))};
      if (k % 2 == 0) {  // half of the views near the target
        const Cell2 t = fp[rng.uniformInt(fp.size())];
        cell = Cell2{std::clamp(t.x + static_cast<int>(rng.uniformInt(5)) - 2, 0, grid.width - 1),
                     std::clamp(t.y + static_cast<int>(rng.uniformInt(5)) - 2, 0, grid.height - 1)};
      }
      if (!sim.moveToCell(cell).success) continue;
      const sim::RgbdFrame f = sim.render();
      const perception::RgbImageView image{f.K.width, f.K.height, f.rgb.data()};
      const SearchObservation o = perception::gridObservation(image, f.camera_pose, f.K, shared,
                                                              perception, ObservationKind::kGrid);
      const SearchObservation want = reference.exact(cell);
      std::vector<int> slot(grid.numCells(), -1);
      for (size_t i = 0; i < want.cells.size(); ++i) slot[want.cells[i]] = static_cast<int>(i);
      for (size_t i = 0; i < o.cells.size(); ++i) {
        const int s = slot[o.cells[i]];
        if (s < 0) continue;  // the same cell rules: only a cell the reference leaves out
        ++st.cells;
        st.cells_wrong += o.values[i] != want.values[s];
      }
      const bool seen = binary_reference.exact(cell).target_seen;
      const bool fired = perception::gridObservation(image, f.camera_pose, f.K, shared, perception,
                                                     ObservationKind::kBinary)
                             .target_seen;
      st.binary_tp += fired && seen;
      st.binary_fp += fired && !seen;
      st.binary_fn += !fired && seen;
      st.binary_tn += !fired && !seen;
      const perception::CloudView cloud{f.points.data(), f.point_rgb.data(), f.points.size()};
      const PoseObservation v =
          perception::voxelObservation(cloud, f.camera_pose, f.K, shared, perception);
      for (size_t i = 0; i < v.voxels.size(); ++i) {
        CellValue want = truth3[v.voxels[i]];
        if (want == CellValue::kBlocked) want = CellValue::kOtherObject;
        ++st.voxels;
        st.voxels_wrong += v.values[i] != want;
      }
    }
  }
  return st;
}

std::pair<double, double> wilsonInterval(long k, long n) {
  if (n <= 0) return {0.0, 1.0};
  const double z = 1.96, p = double(k) / n, d = 1.0 + z * z / n;
  const double centre = (p + z * z / (2.0 * n)) / d;
  const double half = z * std::sqrt(p * (1.0 - p) / n + z * z / (4.0 * n * n)) / d;
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

std::string withModelBlock(const std::string& text, const std::string& block) {
  std::istringstream in(text);
  std::ostringstream out;
  std::string line;
  bool skipping = false;
  while (std::getline(in, line)) {
    const bool top_level = !line.empty() && line[0] != ' ' && line[0] != '#';
    if (skipping && top_level) skipping = false;
    if (line.rfind("model:", 0) == 0) skipping = true;
    if (!skipping) out << line << '\n';
  }
  std::string s = out.str();
  while (s.size() >= 2 && s[s.size() - 1] == '\n' && s[s.size() - 2] == '\n') s.pop_back();
  return s + block;
}

double assumedFlipProbability(const ErrorRates& rates) {
  const double worst = std::max(wilsonInterval(rates.cells_wrong, rates.cells).second,
                                wilsonInterval(rates.voxels_wrong, rates.voxels).second);
  return std::max(0.01, std::ceil(worst / 0.005 - 1e-9) * 0.005);
}

}  // namespace ape
