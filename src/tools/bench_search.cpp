// Benchmarks of the 2D search at the reference scenario: a planning step, a belief update,
// a generative step.
#include <benchmark/benchmark.h>

#include <memory>

#include "active_pose_estimation/config/configuration.h"
#include "active_pose_estimation/core/object_library.h"
#include "active_pose_estimation/search/grid_world.h"
#include "active_pose_estimation/search/search_episode.h"

namespace ape {
namespace {

ObjectLibrary letterL() {
  return ObjectLibrary::loadString("objects:\n  - {name: L, glyph: ['#.', '#.', '##']}\n");
}

// A mid-episode situation: a few steps of a real episode have been taken.
struct Fixture {
  ObjectLibrary lib = letterL();
  const Configuration config;  // the shipped configuration
  const SharedOptions& shared = config.shared;
  SearchOptions options = config.search;
  Scene scene;
  std::unique_ptr<PoseSpace> poses;
  std::unique_ptr<SearchModel> model;
  std::unique_ptr<SearchPlanner> planner;
  std::unique_ptr<GridWorld> world;

  Fixture(int n_sim, int particles, ObservationKind kind = ObservationKind::kGrid) {
    options.observation = kind;
    options.planner.num_simulations = n_sim;
    options.planner.num_particles = particles;
    scene.target = PlacedObject{"L", 1, Cell2{13, 12}};
    poses = std::make_unique<PoseSpace>(lib.get("L"), options.placement, shared.grid,
                                        scene.obstacles);
    model = std::make_unique<SearchModel>(shared, options, poses.get(), scene.agent_start);
    planner = std::make_unique<SearchPlanner>(model.get(), options.planner);
    world = std::make_unique<GridWorld>(scene, lib, shared, options.observation, 7);
    planner->initialiseBelief();
    planner->update(-1, world->observe());
    for (int i = 0; i < 3; ++i) advance();
  }
  void advance() {
    const int a = planner->plan();
    world->move(a, nullptr);
    planner->update(a, world->observe());
  }
};

// One planning step from the situation after a real step (the reused subtree included):
// every iteration plans from a fresh copy of the same planner.
void planningStep(benchmark::State& state, Fixture& f) {
  for (auto _ : state) {
    state.PauseTiming();
    SearchPlanner planner = *f.planner;
    state.ResumeTiming();
    benchmark::DoNotOptimize(planner.plan());
  }
  state.counters["simulations"] = f.options.planner.num_simulations;
}

void BM_SearchPlanningStep(benchmark::State& state) {
  Fixture f(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  planningStep(state, f);
}
BENCHMARK(BM_SearchPlanningStep)->Args({200, 200})->Args({800, 200})->Unit(benchmark::kMicrosecond);

void BM_SearchPlanningStepBinary(benchmark::State& state) {
  Fixture f(200, 200, ObservationKind::kBinary);
  planningStep(state, f);
}
BENCHMARK(BM_SearchPlanningStepBinary)->Unit(benchmark::kMicrosecond);

void BM_SearchBeliefUpdate(benchmark::State& state) {
  Fixture f(200, 200);
  const SearchObservation o = f.world->observe();
  for (auto _ : state) {
    state.PauseTiming();
    SearchModel model = *f.model;  // each update starts from the same context
    SearchPlanner planner(&model, f.options.planner);
    planner.setBelief(f.planner->belief());
    state.ResumeTiming();
    benchmark::DoNotOptimize(planner.update(-1, o));
  }
}
BENCHMARK(BM_SearchBeliefUpdate)->Unit(benchmark::kMicrosecond);

void BM_SearchGenerativeStep(benchmark::State& state) {
  Fixture f(200, 200);
  Rng rng(3);
  SearchState s = f.planner->belief().particles.front(), next;
  const SearchState root = s;
  int64_t steps = 0;
  int depth = 0;
  for (auto _ : state) {
    const int a = f.model->rolloutAction(s, rng);
    const auto r = f.model->step(s, a, &next, rng);
    benchmark::DoNotOptimize(r);
    // Rollouts of the planner's maximum depth from the same root.
    if (r.terminal || ++depth == f.options.planner.max_depth) {
      s = root;
      depth = 0;
    } else {
      s = next;
    }
    ++steps;
  }
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps),
                                                     benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SearchGenerativeStep);

}  // namespace
}  // namespace ape
