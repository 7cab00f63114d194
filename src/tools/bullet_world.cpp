#include "bullet_world.h"

#include <chrono>
#include <stdexcept>
#include <utility>

#include "active_pose_estimation/core/grid_moves.h"
#include "active_pose_estimation/sim/scene_world.h"

namespace ape {

namespace {

sim::SimOptions simOptions(const Scene& scene, const CameraSpec& camera, uint64_t noise_seed) {
  sim::SimOptions o;
  o.grid_width = scene.grid.width;
  o.grid_height = scene.grid.height;
  o.cell_size_m = scene.grid.cell_size_m;
  o.camera_height_m = camera.height_m;
  o.intrinsics = camera.intrinsics;
  o.noise.seed = noise_seed;
  o.start_i = scene.agent_start.x;
  o.start_j = scene.agent_start.y;
  return o;
}

Cell2 simCell(const sim::Simulator& sim) { return Cell2{sim.cell().i, sim.cell().j}; }

// Adds the time from its construction to its destruction to *total.
class AddElapsed {
 public:
  explicit AddElapsed(double* total) : total_(total), start_(std::chrono::steady_clock::now()) {}
  ~AddElapsed() {
    *total_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  AddElapsed(const AddElapsed&) = delete;
  AddElapsed& operator=(const AddElapsed&) = delete;

 private:
  double* total_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace

BulletEpisodeSim::BulletEpisodeSim(std::string urdf_path, CameraSpec camera)
    : urdf_path_(std::move(urdf_path)), camera_(std::move(camera)) {}

void BulletEpisodeSim::begin(const Scene& scene, const ObjectLibrary& lib, uint64_t noise_seed) {
  times = EpisodeTimes();
  AddElapsed timer(&times.setup_s);
  if (!sim_) {
    sim_ = std::make_unique<sim::Simulator>(urdf_path_, simOptions(scene, camera_, noise_seed));
    grid_ = scene.grid;
  } else if (scene.grid.width != grid_.width || scene.grid.height != grid_.height ||
             scene.grid.cell_size_m != grid_.cell_size_m) {
    throw std::invalid_argument("BulletEpisodeSim: every scene of a run must be on one grid");
  }
  // A new simulator is in the state reset() gives, so every episode starts the same way.
  sim_->reset(sim::worldFromScene(scene, lib), noise_seed, scene.agent_start.x,
              scene.agent_start.y);
}

bool BulletEpisodeSim::move(int action, std::string* error) {
  AddElapsed timer(&times.move_s);
  return bulletMove(sim_.get(), grid_, action, error);
}

sim::RgbdFrame BulletEpisodeSim::render() {
  AddElapsed timer(&times.render_s);
  return sim_->render();
}

bool bulletMove(sim::Simulator* sim, const GridSpec& grid, int action, std::string* error) {
  Cell2 to;
  if (!gridMove(grid, simCell(*sim), action, &to, error)) return false;
  const sim::MoveResult r = sim->moveToCell(to.x, to.y);
  if (!r.success) {
    if (error) *error = std::string(actionName(action)) + " refused by the simulator: " + r.message;
    return false;
  }
  return true;
}

BulletSearchWorld::BulletSearchWorld(BulletEpisodeSim* episode,
                                     const perception::PerceptionOptions& perception_options,
                                     ObservationKind kind)
    : episode_(episode), perception_(perception_options), kind_(kind) {
  if (!episode_) throw std::invalid_argument("BulletSearchWorld: no simulator");
}

Cell2 BulletSearchWorld::agentCell() const { return simCell(episode_->sim()); }

bool BulletSearchWorld::move(int action, std::string* error) {
  return episode_->move(action, error);
}

SearchObservation BulletSearchWorld::observe() {
  const sim::RgbdFrame f = episode_->render();
  AddElapsed timer(&episode_->times.perception_s);
  return perception::gridObservation({f.K.width, f.K.height, f.rgb.data()}, f.camera_pose, f.K,
                                     episode_->grid(), perception_, kind_);
}

BulletPoseWorld::BulletPoseWorld(BulletEpisodeSim* episode,
                                 const perception::PerceptionOptions& perception_options)
    : episode_(episode), perception_(perception_options) {
  if (!episode_) throw std::invalid_argument("BulletPoseWorld: no simulator");
}

Cell2 BulletPoseWorld::agentCell() const { return simCell(episode_->sim()); }

bool BulletPoseWorld::move(int action, std::string* error) {
  return episode_->move(action, error);
}

PoseObservation BulletPoseWorld::observe() {
  const sim::RgbdFrame f = episode_->render();
  AddElapsed timer(&episode_->times.perception_s);
  const perception::CloudView cloud{f.points.data(), f.point_rgb.data(), f.points.size()};
  const auto pts = perception::targetPoints(cloud, f.camera_pose, perception_.colours);
  target_points_.insert(target_points_.end(), pts.begin(), pts.end());
  return perception::voxelObservation(cloud, f.camera_pose, f.K, episode_->grid(), perception_);
}

}  // namespace ape
