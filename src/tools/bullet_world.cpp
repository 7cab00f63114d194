#include "bullet_world.h"

#include <chrono>
#include <stdexcept>
#include <utility>

#include "active_pose_estimation/core/grid_moves.h"
#include "active_pose_estimation/sim/scene_world.h"

namespace ape {

namespace {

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

BulletEpisodeSim::BulletEpisodeSim(std::string urdf_path, CameraSpec camera,
                                   sim::SensorProfile sensor, bool arm_error)
    : urdf_path_(std::move(urdf_path)),
      camera_(std::move(camera)),
      sensor_(std::move(sensor)),
      arm_error_(arm_error) {}

void BulletEpisodeSim::begin(const Scene& scene, const ObjectLibrary& lib, uint64_t noise_seed) {
  times = EpisodeTimes();
  AddElapsed timer(&times.setup_s);
  if (sim_) {
    sim::startScene(sim_.get(), scene, lib, noise_seed);
    return;
  }
  sim::SimOptions options;
  options.camera = camera_;
  options.sensor = sensor_;
  options.arm_error = arm_error_;
  sim_ = sim::makeSceneSimulator(urdf_path_, options, scene, lib, noise_seed);
}

bool BulletEpisodeSim::move(int action, std::string* error) {
  AddElapsed timer(&times.move_s);
  return bulletMove(sim_.get(), action, error);
}

sim::RgbdFrame BulletEpisodeSim::render() {
  AddElapsed timer(&times.render_s);
  return sim_->render();
}

bool bulletMove(sim::Simulator* sim, int action, std::string* error) {
  Cell2 to;
  if (!sim->cameraCells().move(sim->cell(), action, &to, error)) return false;
  const sim::MoveResult r = sim->moveToCell(to);
  if (!r.success) {
    if (error) *error = std::string(actionName(action)) + " refused by the simulator: " + r.message;
    return false;
  }
  return true;
}

BulletSearchWorld::BulletSearchWorld(BulletEpisodeSim* episode, const SharedOptions& shared,
                                     const perception::PerceptionOptions& perception_options,
                                     ObservationKind kind)
    : episode_(episode), shared_(shared), perception_(perception_options), kind_(kind) {
  if (!episode_) throw std::invalid_argument("BulletSearchWorld: no simulator");
}

Cell2 BulletSearchWorld::agentCell() const { return episode_->sim().cell(); }

bool BulletSearchWorld::move(int action, std::string* error) {
  return episode_->move(action, error);
}

SearchObservation BulletSearchWorld::observe() {
  const sim::RgbdFrame f = episode_->render();
  AddElapsed timer(&episode_->times.perception_s);
  return perception::gridObservation({f.K.width, f.K.height, f.rgb.data()}, f.camera_pose, f.K,
                                     shared_, perception_, kind_);
}

BulletPoseWorld::BulletPoseWorld(BulletEpisodeSim* episode, const SharedOptions& shared,
                                 const perception::PerceptionOptions& perception_options)
    : episode_(episode), shared_(shared), perception_(perception_options) {
  if (!episode_) throw std::invalid_argument("BulletPoseWorld: no simulator");
}

Cell2 BulletPoseWorld::agentCell() const { return episode_->sim().cell(); }

bool BulletPoseWorld::move(int action, std::string* error) {
  return episode_->move(action, error);
}

PoseObservation BulletPoseWorld::observe() {
  const sim::RgbdFrame f = episode_->render();
  AddElapsed timer(&episode_->times.perception_s);
  const perception::CloudView cloud{f.points.data(), f.point_rgb.data(), f.points.size()};
  const auto pts = perception::targetPoints(cloud, f.camera_pose, f.K, perception_);
  target_points_.insert(target_points_.end(), pts.begin(), pts.end());
  return perception::voxelObservation(cloud, f.camera_pose, f.K, shared_, perception_);
}

BulletHierarchyWorld::BulletHierarchyWorld(BulletEpisodeSim* episode, const Configuration& config)
    : search_(episode, config.shared, config.perception, config.search.observation),
      pose_(episode, config.shared, config.perception) {}

}  // namespace ape
