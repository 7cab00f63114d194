// Google Benchmark microbenchmarks of perception (ape_perception) at the reference camera:
// one 64 x 64 RGB image -> grid observation, one organised cloud -> 3D voxel observation, and
// the final ICP refinement of the pose from the target's points of three views.
// The frames are rendered once by ape_sim (an upright T among distractors). BENCHMARK_MAIN
// lives in bench_main.cpp.
#include <string>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>

#include "package_files.h"

#include "active_pose_estimation/core/object_library.h"
#include "active_pose_estimation/core/scene.h"
#include "active_pose_estimation/perception/perception.h"
#include "active_pose_estimation/sim/scene_world.h"
#include "active_pose_estimation/sim/simulator.h"

namespace {

// A frame over an upright T with a flat O beside it; the shared options of the scene's grid.
struct BenchFrame {
  ape::SharedOptions shared;
  ape::sim::RgbdFrame frame;
};

BenchFrame renderBenchFrame() {
  const auto lib = ape::ObjectLibrary::loadFile(ape::packageFile("config/objects.yaml"));
  ape::Scene scene;
  scene.target = ape::PlacedObject{"T", 4, ape::Cell2{9, 9}};
  scene.distractors.push_back(ape::PlacedObject{"O", 0, ape::Cell2{11, 11}});
  ape::sim::SimOptions options;
  options.start = ape::Cell2{10, 10};
  ape::sim::Simulator sim(ape::packageFile("urdf/panda.urdf"), options);
  sim.setWorld(ape::sim::worldFromScene(scene, lib));
  BenchFrame b;
  b.shared.grid = scene.grid;
  b.frame = sim.render();
  return b;
}

void BM_PerceptionGrid(benchmark::State& state) {
  const BenchFrame b = renderBenchFrame();
  const ape::perception::PerceptionOptions options;
  const ape::perception::RgbImageView image{b.frame.K.width, b.frame.K.height, b.frame.rgb.data()};
  for (auto _ : state) {
    auto o = ape::perception::gridObservation(image, b.frame.camera_pose, b.frame.K, b.shared,
                                              options, ape::ObservationKind::kGrid);
    benchmark::DoNotOptimize(o.values.data());
  }
}
BENCHMARK(BM_PerceptionGrid)->Unit(benchmark::kMicrosecond);

void BM_PerceptionVoxels(benchmark::State& state) {
  const BenchFrame b = renderBenchFrame();
  const ape::perception::PerceptionOptions options;
  const ape::perception::CloudView cloud{b.frame.points.data(), b.frame.point_rgb.data(),
                                         b.frame.points.size()};
  for (auto _ : state) {
    auto o = ape::perception::voxelObservation(cloud, b.frame.camera_pose, b.frame.K, b.shared,
                                               options);
    benchmark::DoNotOptimize(o.values.data());
  }
}
BENCHMARK(BM_PerceptionVoxels)->Unit(benchmark::kMicrosecond);

void BM_PerceptionIcpRefinement(benchmark::State& state) {
  const auto lib = ape::ObjectLibrary::loadFile(ape::packageFile("config/objects.yaml"));
  ape::Scene scene;
  scene.target = ape::PlacedObject{"T", 4, ape::Cell2{9, 9}};
  ape::sim::SimOptions sim_options;
  sim_options.start = ape::Cell2{9, 9};
  ape::sim::Simulator sim(ape::packageFile("urdf/panda.urdf"), sim_options);
  sim.setWorld(ape::sim::worldFromScene(scene, lib));
  const ape::perception::PerceptionOptions options;
  std::vector<Eigen::Vector3d> points;
  for (const ape::Cell2 cell : {ape::Cell2{9, 9}, ape::Cell2{11, 9}, ape::Cell2{9, 11}}) {
    sim.moveToCell(cell);
    const ape::sim::RgbdFrame f = sim.render();
    const ape::perception::CloudView cloud{f.points.data(), f.point_rgb.data(), f.points.size()};
    const auto p = ape::perception::targetPoints(cloud, f.camera_pose, f.K, options);
    points.insert(points.end(), p.begin(), p.end());
  }
  for (auto _ : state) {
    const auto refined = ape::perception::refineEstimate(scene.target, lib, scene.grid.cell_size_m,
                                                         points, options.icp);
    benchmark::DoNotOptimize(refined.pose);
  }
  state.counters["points"] = static_cast<double>(points.size());
}
BENCHMARK(BM_PerceptionIcpRefinement)->Unit(benchmark::kMillisecond);

}  // namespace
