// Benchmarks of the 3D pose estimation at the reference scenario: a planning step from the
// search's hand-off and from a uniform prior, and one belief update.
#include <benchmark/benchmark.h>

#include <memory>

#include "active_pose_estimation/config/configuration.h"
#include "active_pose_estimation/pose/pose_episode.h"

namespace ape {
namespace {

struct PoseFixture {
  ObjectLibrary lib = ObjectLibrary::loadString(
      "objects:\n  - {name: L, glyph: ['#.', '#.', '##']}\n");
  const Configuration config;  // the shipped configuration
  const SharedOptions& shared = config.shared;
  PoseOptions options = config.pose;
  Scene scene;
  std::unique_ptr<PoseSpace3D> poses;
  std::unique_ptr<PoseModel> model;
  std::unique_ptr<pomcp::Planner<PoseModel>> planner;
  std::unique_ptr<PoseGridWorld> world;

  explicit PoseFixture(PosePrior prior) {
    scene.target = PlacedObject{"L", 5, Cell2{9, 8}};  // upright: which way the foot points?
    poses = std::make_unique<PoseSpace3D>(lib.get("L"), options.placement, shared.grid,
                                          scene.obstacles);
    const Cell2 start{11, 9};
    BeliefHandOff h;
    h.object = "L";
    h.grid = shared.grid;
    h.map = Grid2D(shared.grid.width, shared.grid.height);
    h.particles = {{1.0, scene.target}};
    model = std::make_unique<PoseModel>(shared, options, poses.get(), start,
                                        prior == PosePrior::kHandOff ? h.map : Grid2D{});
    planner = std::make_unique<pomcp::Planner<PoseModel>>(model.get(), options.planner);
    if (prior == PosePrior::kHandOff) {
      planner->setBelief(handOffBelief(h, *poses, model->agentIndex()));
    } else {
      planner->initialiseBelief();
    }
    world = std::make_unique<PoseGridWorld>(scene, lib, shared, start, 3);
    planner->update(-1, world->observe());
  }
};

void posePlanningStep(benchmark::State& state, PosePrior prior) {
  PoseFixture f(prior);
  for (auto _ : state) {
    state.PauseTiming();
    pomcp::Planner<PoseModel> planner = *f.planner;
    state.ResumeTiming();
    benchmark::DoNotOptimize(planner.plan());
  }
}

void BM_PosePlanningStepHandOff(benchmark::State& state) { posePlanningStep(state, PosePrior::kHandOff); }
BENCHMARK(BM_PosePlanningStepHandOff)->Unit(benchmark::kMicrosecond);

void BM_PosePlanningStepUniform(benchmark::State& state) { posePlanningStep(state, PosePrior::kUniform); }
BENCHMARK(BM_PosePlanningStepUniform)->Unit(benchmark::kMillisecond);

// The first step after the hand-off: a fresh model, so no view of the camera is cached yet.
void posePlanningStepCold(benchmark::State& state, PosePrior prior) {
  PoseFixture f(prior);
  for (auto _ : state) {
    state.PauseTiming();
    PoseModel model(f.shared, f.options, f.poses.get(), f.model->agentCell(), Grid2D{});
    pomcp::Planner<PoseModel> planner(&model, f.options.planner);
    planner.setBelief(f.planner->belief());
    state.ResumeTiming();
    benchmark::DoNotOptimize(planner.plan());
  }
}

void BM_PosePlanningStepColdHandOff(benchmark::State& state) {
  posePlanningStepCold(state, PosePrior::kHandOff);
}
BENCHMARK(BM_PosePlanningStepColdHandOff)->Unit(benchmark::kMillisecond);

void BM_PosePlanningStepColdUniform(benchmark::State& state) {
  posePlanningStepCold(state, PosePrior::kUniform);
}
BENCHMARK(BM_PosePlanningStepColdUniform)->Unit(benchmark::kMillisecond);

void BM_PoseBeliefUpdate(benchmark::State& state) {
  PoseFixture f(PosePrior::kHandOff);
  const PoseObservation o = f.world->observe();
  for (auto _ : state) {
    state.PauseTiming();
    PoseModel model = *f.model;
    pomcp::Planner<PoseModel> planner(&model, f.options.planner);
    planner.setBelief(f.planner->belief());
    state.ResumeTiming();
    benchmark::DoNotOptimize(planner.update(-1, o));
  }
}
BENCHMARK(BM_PoseBeliefUpdate)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace ape
