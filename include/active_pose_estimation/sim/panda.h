// Kinematic model of the Franka Emika Panda carrying a down-looking camera (doc/design.md sections 1, 12).
//
// Frames: `table` (REP 105 style, origin at the outer corner of grid cell (0, 0), z up),
// `panda_link0` (the arm base, placed in the table frame by `table_T_base`), and
// `camera_optical_frame` (REP 103 optical: z along the viewing direction, x right, y down).
// Units: metres and radians throughout.
//
// The URDF is read with urdf::Model and turned into a KDL chain panda_link0 ->
// camera_optical_frame with kdl_parser. Inverse kinematics: KDL's Levenberg-Marquardt
// solver (ChainIkSolverPos_LMA) from several seeds, then a walk along the arm's self-motion
// (the one-dimensional null space of the 6x7 Jacobian) that maximises the smallest distance
// to any joint limit.
//
// Not thread-safe: the KDL solvers keep scratch state. Use one instance per thread.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ape::sim {

constexpr int kPandaJoints = 7;
/// Joint positions panda_joint1..7, radians.
using Joints = Eigen::Matrix<double, kPandaJoints, 1>;

struct IkOptions {
  double position_tolerance_m = 1e-6;    ///< accepted residual position error
  double orientation_tolerance_rad = 1e-6;  ///< accepted residual orientation error
  double trace_step_rad = 0.05;          ///< joint-space step of the self-motion walk
  int max_trace_steps = 160;             ///< per direction
  /// A walk stops where it leaves the joint limits by more than this (negative margin).
  double trace_exit_margin_rad = -0.25;
  /// The seed's own branch is kept (continuity) unless another seed improves the margin
  /// by more than this.
  double continuity_slack_rad = 0.02;
};

class PandaKinematics {
 public:
  /// Loads `urdf_path` (plain URDF). `table_T_base`: pose of panda_link0 in the table frame.
  /// Throws std::invalid_argument if the file is missing or unreadable, std::runtime_error
  /// if it lacks the chain panda_link0 -> camera_optical_frame with 7 revolute joints.
  PandaKinematics(const std::string& urdf_path, const Eigen::Isometry3d& table_T_base,
                  const IkOptions& ik_options = IkOptions());
  ~PandaKinematics();
  PandaKinematics(const PandaKinematics&) = delete;
  PandaKinematics& operator=(const PandaKinematics&) = delete;
  PandaKinematics(PandaKinematics&&) noexcept;
  PandaKinematics& operator=(PandaKinematics&&) noexcept;

  /// Base pose for the reference scenario: base at `position_m` in the table frame, rotated
  /// by `yaw_rad` about table z (pi/2: base x axis = table +y, doc/design.md section 1).
  static Eigen::Isometry3d basePose(const Eigen::Vector3d& position_m, double yaw_rad);

  /// The camera pose "over (x, y) at height h, looking straight down" (ape::cameraPoseAt() of
  /// an untilted camera: optical z = table -z, optical x = table +x, optical y = table -y).
  static Eigen::Isometry3d cameraDownPose(double x_m, double y_m, double height_m);

  /// Camera optical frame in the table frame.
  Eigen::Isometry3d forwardKinematics(const Joints& q) const;

  /// IK for cameraDownPose(x_m, y_m, height_m). nullopt if unreachable within the joint
  /// limits; never throws.
  std::optional<Joints> solveCameraOver(double x_m, double y_m, double height_m,
                                        const Joints& seed) const;

  /// IK for any optical-frame pose in the table frame; the result respects the joint limits
  /// and maximises (along the self-motion of the seed's branch, and over a fixed set of
  /// extra seeds) the smallest distance to a joint limit. nullopt if unreachable.
  std::optional<Joints> solve(const Eigen::Isometry3d& table_T_camera, const Joints& seed) const;

  /// Smallest distance to a joint limit, radians (negative if a limit is violated).
  double limitMargin(const Joints& q) const;
  bool withinLimits(const Joints& q) const { return limitMargin(q) >= 0.0; }

  const Joints& lowerLimits() const { return lower_; }
  const Joints& upperLimits() const { return upper_; }
  const std::array<std::string, kPandaJoints>& jointNames() const { return joint_names_; }
  const Eigen::Isometry3d& tableTBase() const { return table_T_base_; }
  /// A comfortable default posture (elbow up, flange down); a good first seed.
  Joints homeJoints() const;

  struct Impl;  ///< implementation detail (KDL chain and solvers)

 private:
  std::unique_ptr<Impl> impl_;
  Eigen::Isometry3d table_T_base_;
  IkOptions ik_options_;
  Joints lower_, upper_;
  std::array<std::string, kPandaJoints> joint_names_;
};

}  // namespace ape::sim
