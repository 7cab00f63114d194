// Google Benchmark microbenchmarks of the simulator (ape_sim): one rendered 64 x 64 RGB-D +
// cloud frame, under each shipped sensor profile (ideal, d405, d435); one move to a visited cell (look-up + render); the IK of a cell's first visit;
// an episode's start, by reset and by a new simulator. BENCHMARK_MAIN lives in bench_main.cpp.
#include <string>

#include <benchmark/benchmark.h>

#include "package_files.h"

#include "active_pose_estimation/sim/simulator.h"

namespace {

// A reference-like scene: an L of red cubes, two blue distractor cubes, a grey obstacle.
ape::sim::WorldDescription benchWorld() {
  using ape::Cell3;
  using ape::sim::cellCube;
  ape::sim::WorldDescription w;
  const ape::GridSpec g;  // the reference grid
  const Eigen::Vector3f red(0.85f, 0.1f, 0.1f), blue(0.1f, 0.2f, 0.85f), grey(0.4f, 0.4f, 0.4f);
  for (int y = 9; y <= 11; ++y) w.boxes.push_back(cellCube(g, Cell3{9, y, 0}, red, 1));
  w.boxes.push_back(cellCube(g, Cell3{10, 9, 0}, red, 1));
  w.boxes.push_back(cellCube(g, Cell3{12, 12, 0}, blue, 2));
  w.boxes.push_back(cellCube(g, Cell3{12, 12, 1}, blue, 2));
  w.boxes.push_back(cellCube(g, Cell3{7, 11, 0}, grey, 3));
  return w;
}

// state.range(0): the profile, an index into kSensors.
const char* const kSensors[] = {"ideal", "d405", "d435"};

void BM_SimRender64(benchmark::State& state) {
  ape::sim::SimOptions options;
  options.start = ape::Cell2{10, 10};
  const char* sensor = kSensors[state.range(0)];
  options.sensor = ape::sim::loadSensorProfileFile(
      ape::packageFile(std::string("config/sensors/") + sensor + ".yaml"));
  state.SetLabel(sensor);
  ape::sim::Simulator sim(ape::packageFile("urdf/panda.urdf"), options);
  sim.setWorld(benchWorld());
  const double rays = double(options.camera.intrinsics.width) * options.camera.intrinsics.height;
  for (auto _ : state) {
    ape::sim::RgbdFrame frame = sim.render();
    benchmark::DoNotOptimize(frame.depth.data());
  }
  state.counters["rays_per_s"] =
      benchmark::Counter(rays * double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimRender64)->Unit(benchmark::kMicrosecond)->DenseRange(0, 2);

void BM_SimMove(benchmark::State& state) {
  ape::sim::SimOptions options;
  options.start = ape::Cell2{8, 8};
  ape::sim::Simulator sim(ape::packageFile("urdf/panda.urdf"), options);
  sim.setWorld(benchWorld());
  // A closed square walk of single-cell moves, as the planner makes them.
  const ape::Cell2 path[] = {{9, 8}, {10, 8}, {10, 9}, {10, 10}, {9, 10}, {8, 10}, {8, 9}, {8, 8}};
  std::size_t k = 0;
  for (auto _ : state) {
    const auto result = sim.moveToCell(path[k]);
    if (!result.success) state.SkipWithError(result.message.c_str());
    ape::sim::RgbdFrame frame = sim.render();
    benchmark::DoNotOptimize(frame.depth.data());
    k = (k + 1) % (sizeof(path) / sizeof(path[0]));
  }
}
BENCHMARK(BM_SimMove)->Unit(benchmark::kMillisecond);

// The IK a cell costs on its first visit (Simulator::moveToCell solves it once per cell).
void BM_SimIkFirstVisit(benchmark::State& state) {
  ape::sim::Simulator sim(ape::packageFile("urdf/panda.urdf"));
  const auto& kinematics = sim.kinematics();
  const ape::GridSpec& g = sim.grid();
  int k = 0;
  for (auto _ : state) {
    const auto q = kinematics.solve(
        ape::cameraPoseOverCell(g, ape::Cell2{k % g.width, (7 * k) % g.height}, sim.options().camera),
        kinematics.homeJoints());
    if (!q) state.SkipWithError("unreachable cell");
    benchmark::DoNotOptimize(q);
    ++k;
  }
}
BENCHMARK(BM_SimIkFirstVisit)->Unit(benchmark::kMillisecond);

// An episode's start in ape_experiment: the run's simulator reset to a new scene and seed.
void BM_SimEpisodeStartByReset(benchmark::State& state) {
  ape::sim::Simulator sim(ape::packageFile("urdf/panda.urdf"));
  const ape::sim::WorldDescription world = benchWorld();
  uint64_t seed = 1;
  for (auto _ : state) sim.reset(sim.grid(), world, seed++, ape::Cell2{8, 8});
}
BENCHMARK(BM_SimEpisodeStartByReset)->Unit(benchmark::kMicrosecond);

// The same start by a new simulator (the URDF, the kinematics, the start cell's IK), as the
// tool did per episode before.
void BM_SimEpisodeStartByNewSimulator(benchmark::State& state) {
  ape::sim::SimOptions options;
  options.start = ape::Cell2{8, 8};
  const ape::sim::WorldDescription world = benchWorld();
  for (auto _ : state) {
    ape::sim::Simulator sim(ape::packageFile("urdf/panda.urdf"), options);
    sim.setWorld(world);
    benchmark::DoNotOptimize(&sim);
  }
}
BENCHMARK(BM_SimEpisodeStartByNewSimulator)->Unit(benchmark::kMillisecond);

}  // namespace
