#include "active_pose_estimation/sim/scene_world.h"

#include <algorithm>
#include <stdexcept>

namespace ape::sim {

WorldDescription worldFromScene(const ape::Scene& scene, const ape::ObjectLibrary& library,
                                const SceneColours& colours) {
  if (!scene.distractors.empty() && colours.distractors.empty())
    throw std::invalid_argument("SceneColours.distractors: empty, but the scene has distractors");
  if (!(colours.table_margin_m >= 0.0))
    throw std::invalid_argument("SceneColours.table_margin_m: must be >= 0");
  const double c = scene.grid.cell_size_m;
  WorldDescription world;
  world.table_size_x_m = scene.grid.width * c + 2.0 * colours.table_margin_m;
  world.table_size_y_m = scene.grid.height * c + 2.0 * colours.table_margin_m;
  world.table_center_xy_m =
      Eigen::Vector2d(0.5 * scene.grid.width * c, 0.5 * scene.grid.height * c);
  world.table_rgb = colours.table;

  // An object's cubes where they lie, on the grid or off it.
  auto cubes = [&](const ape::PlacedObject& p, const Eigen::Vector3f& rgb, int label) {
    for (const Eigen::Vector3d& centre : p.cubeCentres(library)) {
      Box box;
      box.center_m = c * centre;
      box.half_extents_m = Eigen::Vector3d::Constant(0.5 * c);
      box.yaw_rad = p.cubeYawRad();
      box.rgb = rgb;
      box.label = label;
      world.boxes.push_back(box);
    }
  };
  cubes(scene.target, colours.target, kLabelTarget);
  const std::vector<std::string>& names = ape::distractorColourNames();
  for (std::size_t d = 0; d < scene.distractors.size(); ++d) {
    const ape::PlacedObject& p = scene.distractors[d];
    // Named, the target's, or the next in turn.
    std::size_t k = d;
    if (!p.colour.empty() && !p.targetColoured())
      k = std::find(names.begin(), names.end(), p.colour) - names.begin();
    cubes(p,
          p.targetColoured() ? colours.target : colours.distractors[k % colours.distractors.size()],
          kLabelDistractor);
  }
  const int levels = std::max(1, scene.grid.levels);
  for (const ape::Cell2& o : scene.obstacles) {
    Box box;
    box.center_m = scene.grid.cellCentre(o) + Eigen::Vector3d(0.0, 0.0, 0.5 * levels * c);
    box.half_extents_m = Eigen::Vector3d(0.5 * c, 0.5 * c, 0.5 * levels * c);
    box.rgb = colours.obstacle;
    box.label = kLabelObstacle;
    world.boxes.push_back(box);
  }
  return world;
}

std::unique_ptr<Simulator> makeSceneSimulator(const std::string& urdf_path, SimOptions options,
                                              const ape::Scene& scene,
                                              const ape::ObjectLibrary& library,
                                              uint64_t noise_seed, const SceneColours& colours) {
  options.grid = scene.grid;
  options.start = scene.agent_start;
  options.noise_seed = noise_seed;
  auto sim = std::make_unique<Simulator>(urdf_path, options);
  startScene(sim.get(), scene, library, noise_seed, colours);
  return sim;
}

void startScene(Simulator* sim, const ape::Scene& scene, const ape::ObjectLibrary& library,
                uint64_t noise_seed, const SceneColours& colours) {
  if (!sim) throw std::invalid_argument("startScene: no simulator");
  sim->reset(scene.grid, worldFromScene(scene, library, colours), noise_seed, scene.agent_start);
}

}  // namespace ape::sim
