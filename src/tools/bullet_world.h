// The `bullet` world of ape_experiment: the search and pose phases of one episode see the
// scene through one shared ape::sim::Simulator (Bullet ray-cast RGB-D camera on the Panda) and
// ape_perception, instead of the grid world's ground truth with flipped cells.
//
// Frames: the simulator's `table` frame is the grid's (origin at the outer corner of cell
// (0, 0), z up); camera poses are the forward kinematics of the joints the IK reached.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "active_pose_estimation/hierarchy/hierarchy.h"
#include "active_pose_estimation/perception/perception.h"
#include "active_pose_estimation/pose/pose_episode.h"
#include "active_pose_estimation/sim/simulator.h"
#include "experiment.h"

namespace ape {

// The simulator of a run, one episode at a time: begin() starts the episode's scene in it
// (sim::startScene: the scene's boxes, the arm over its start cell, the camera noise seeded
// by noise_seed). The first episode builds the Simulator (the URDF, the kinematics:
// sim::makeSceneSimulator); the next ones reset it, which leaves it in the state a new one
// would be in, so an episode's outcome does not depend on the episodes before it. Throws
// std::runtime_error when the URDF does not load or the start cell is out of reach.
class BulletEpisodeSim {
 public:
  BulletEpisodeSim(std::string urdf_path, CameraSpec camera, sim::SensorProfile sensor,
                   bool arm_error = false);
  void begin(const Scene& scene, const ObjectLibrary& lib, uint64_t noise_seed);
  // A move (bulletMove) and a render of the current episode, timed into `times`.
  bool move(int action, std::string* error);
  sim::RgbdFrame render();

  sim::Simulator& sim() { return *sim_; }
  // The current episode's setup, moves, renders and perception; begin() clears them and
  // times itself as setup_s.
  EpisodeTimes times;

 private:
  std::string urdf_path_;
  CameraSpec camera_;
  sim::SensorProfile sensor_;
  bool arm_error_ = false;
  std::unique_ptr<sim::Simulator> sim_;
};

// Moves refused off the grid (as the grid world) or by the simulator (out of reach).
bool bulletMove(sim::Simulator* sim, int action, std::string* error);

class BulletSearchWorld : public SearchWorld {
 public:
  // `episode` and the options must outlive the world; observations of `kind`.
  BulletSearchWorld(BulletEpisodeSim* episode, const SharedOptions& shared,
                    const perception::PerceptionOptions& perception_options, ObservationKind kind);
  Cell2 agentCell() const override;
  bool move(int action, std::string* error) override;
  // Renders from the current cell; the grid observation or the binary bit of the RGB image.
  SearchObservation observe() override;

 private:
  BulletEpisodeSim* episode_;
  const SharedOptions& shared_;
  const perception::PerceptionOptions& perception_;
  ObservationKind kind_;
};

class BulletPoseWorld : public PoseWorld {
 public:
  // `episode` and the options must outlive the world; it continues where the search left
  // the arm.
  BulletPoseWorld(BulletEpisodeSim* episode, const SharedOptions& shared,
                  const perception::PerceptionOptions& perception_options);
  Cell2 agentCell() const override;
  bool move(int action, std::string* error) override;
  // Renders from the current cell; the voxel observation of the cloud. Also keeps the target's
  // points (table frame) for the final estimate's refinement.
  PoseObservation observe() override;
  const std::vector<Eigen::Vector3d>& targetPoints() const { return target_points_; }
  void clearTargetPoints() { target_points_.clear(); }

 private:
  BulletEpisodeSim* episode_;
  const SharedOptions& shared_;
  const perception::PerceptionOptions& perception_;
  std::vector<Eigen::Vector3d> target_points_;
};

// Both phases of one episode in the run's simulator, after begin() started its scene.
class BulletHierarchyWorld : public HierarchyWorld {
 public:
  // `episode` and `config` must outlive the world.
  BulletHierarchyWorld(BulletEpisodeSim* episode, const Configuration& config);
  SearchWorld& search() override { return search_; }
  PoseWorld& pose() override { return pose_; }
  // The arm is where the pose phase left it; the search's world reads it from there.
  void resumeSearch() override { pose_.clearTargetPoints(); }
  const std::vector<Eigen::Vector3d>* targetPoints() const override {
    return &pose_.targetPoints();
  }

 private:
  BulletSearchWorld search_;
  BulletPoseWorld pose_;
};

}  // namespace ape
