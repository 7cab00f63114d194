// Facade of the ROS-free simulator: a Panda (kinematics only) carrying a down-looking RGB-D
// camera over a grid of cells on a table (doc/design.md section 1).
//
// Frames: `table` (origin at the outer corner of cell (0, 0), x and y along the grid, z up);
// the camera's REP 103 optical frame. Cells are the core's (GridSpec, Cell2): cell (x, y) has
// its centre at GridSpec::cellCentre. Units: metres, radians.
//
// What the camera sees is what the arm does: cameraPose() and render() use the forward
// kinematics of the joints actually reached by the IK, not the requested pose. The joints
// over a cell depend on the cell alone (moveToCell).
// Not thread-safe; use one Simulator per thread.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "active_pose_estimation/core/camera.h"
#include "active_pose_estimation/core/grid.h"
#include "active_pose_estimation/sim/panda.h"
#include "active_pose_estimation/sim/rgbd_camera.h"
#include "active_pose_estimation/sim/world.h"

namespace ape::sim {

struct SimOptions {
  GridSpec grid;      ///< the table's cells (the camera moves between their centres)
  CameraSpec camera;  ///< intrinsics (default: 64 x 64, a 0.10 m footprint at 0.20 m) and
                      ///< the optical centre's height above the table top
  SensorProfile sensor;    ///< the camera's noise, range limits and light (default: ideal)
  uint64_t noise_seed = 1; ///< the camera's generator (RgbdCamera) and the arm's errors
  /// The sensor profile's arm errors (ArmProfile): the camera renders from a true pose that
  /// differs from the reported one (cameraPose(), what TF shows) by a hand-eye error drawn
  /// per episode and a repeatability error drawn per move. Off: the two are the same.
  bool arm_error = false;
  Eigen::Vector3d base_position_m{0.20, -0.35, 0.0};  ///< panda_link0 in the table frame
  double base_yaw_rad = M_PI / 2;                      ///< base x axis = table +y
  Cell2 start;                                         ///< the camera's first cell
  IkOptions ik;
  /// Throws std::invalid_argument naming the field ("grid.width", "camera.height_m", "start").
  void validate() const;
};

struct MoveResult {
  bool success = false;
  std::string message;
};

class Simulator {
 public:
  /// Loads the URDF, builds an empty world (the table only) and moves to the start cell.
  /// Throws std::invalid_argument for a bad option or a missing URDF, std::runtime_error if
  /// the start cell is unreachable.
  explicit Simulator(const std::string& urdf_path, const SimOptions& options = SimOptions());
  ~Simulator();

  /// Replaces the scene. Throws std::invalid_argument for an invalid description.
  void setWorld(const WorldDescription& description);

  /// Starts over in the state a new Simulator for `grid` would be in: the scene
  /// `description`, the camera's noise generator reseeded with `noise_seed`, the camera over
  /// `start`. Keeps the kinematics, and on the same grid the cells' joints (they depend on
  /// nothing that changes), so it costs far less than a new Simulator; another grid starts
  /// its cells' joints afresh. Throws std::invalid_argument for an invalid grid or
  /// description or a start cell off the grid, std::runtime_error for one out of reach; on
  /// a throw nothing has changed.
  void reset(const GridSpec& grid, const WorldDescription& description, uint64_t noise_seed,
             Cell2 start);

  /// Moves the camera over `cell`, one of cameraCells(): the grid's, and for a tilted camera
  /// the margin beyond it from which the cells along its edges come into view (core
  /// cameraCells()). Refuses a cell off those or out of reach with a
  /// message saying why, and then changes nothing. The joints over a cell are a function of
  /// the cell alone: the IK from the home posture (PandaKinematics::solve also tries its
  /// fixed extra seeds and walks the self-motion to the largest joint-limit margin), solved
  /// on the first visit and remembered. So where the camera is, and what it sees, never
  /// depends on the path that led there (episodes and shards repeat exactly), and a move to a
  /// cell visited before costs a look-up.
  MoveResult moveToCell(Cell2 cell);

  const GridSpec& grid() const { return options_.grid; }
  /// The cells the camera may be over (cameraCells() of the grid and the camera).
  const CameraCells& cameraCells() const { return cameras_; }
  Cell2 cell() const { return cell_; }
  const Joints& joints() const { return joints_; }
  /// Optical frame in the table frame as the arm reports it: forward kinematics of joints()
  /// (what TF shows, and a frame's camera_pose).
  Eigen::Isometry3d cameraPose() const { return camera_pose_; }
  /// Where the camera truly is: cameraPose() composed with the arm's errors (the same
  /// without SimOptions::arm_error).
  Eigen::Isometry3d trueCameraPose() const { return camera_pose_ * arm_error_ * move_error_; }
  /// One RGB-D frame + organised cloud rendered from trueCameraPose(); its camera_pose is
  /// cameraPose(), the pose perception is told.
  RgbdFrame render();

  const SimOptions& options() const { return options_; }
  const PandaKinematics& kinematics() const { return kinematics_; }
  const World& world() const { return *world_; }
  RgbdCamera& camera() { return camera_; }

 private:
  SimOptions options_;
  PandaKinematics kinematics_;
  RgbdCamera camera_;
  std::unique_ptr<World> world_;
  CameraCells cameras_;
  /// The joints over `cell` (one of cameras_): solved on the first call, then remembered;
  /// nullopt if out of reach.
  const std::optional<Joints>& cellJoints(Cell2 cell);
  /// The IK over `cell` of `grid` from the home posture; nullopt if out of reach.
  std::optional<Joints> solveCell(const GridSpec& grid, Cell2 cell) const;

  Cell2 cell_;
  Joints joints_;
  std::vector<std::optional<Joints>> cell_joints_;  ///< per camera cell (CameraCells::index)
  std::vector<bool> cell_solved_;
  Eigen::Isometry3d camera_pose_ = Eigen::Isometry3d::Identity();
  /// The arm's errors (SimOptions::arm_error): the episode's hand-eye error, the latest
  /// move's repeatability error, and their generator (reseeded with the noise seed).
  Eigen::Isometry3d arm_error_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d move_error_ = Eigen::Isometry3d::Identity();
  Rng arm_rng_;
  void drawEpisodeArmError(uint64_t noise_seed);
};

}  // namespace ape::sim
