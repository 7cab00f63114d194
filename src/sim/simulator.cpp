#include "active_pose_estimation/sim/simulator.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace ape::sim {

namespace {
std::string cellText(Cell2 c) {
  return "(" + std::to_string(c.x) + ", " + std::to_string(c.y) + ")";
}

// The arm's errors draw from their own stream of the noise seed (the camera's frames use
// the seed itself, RgbdCamera its streams 1 and 2).
constexpr uint64_t kArmStream = 3;

// A rigid motion with N(0, sigma_m) per axis of translation and N(0, sigma_deg) per axis of
// a rotation vector.
Eigen::Isometry3d smallMotion(double sigma_m, double sigma_deg, Rng& rng) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  if (sigma_m == 0.0 && sigma_deg == 0.0) return t;
  Eigen::Vector3d w;
  for (int k = 0; k < 3; ++k) t.translation()(k) = sigma_m * rng.normal();
  for (int k = 0; k < 3; ++k) w(k) = sigma_deg * M_PI / 180.0 * rng.normal();
  if (w.norm() > 0.0) t.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  return t;
}
}  // namespace

void SimOptions::validate() const {
  grid.validate();
  camera.validate();  // "camera.<field>: ..."
  if (!base_position_m.allFinite()) throw std::invalid_argument("base_position_m: not finite");
  if (!std::isfinite(base_yaw_rad)) throw std::invalid_argument("base_yaw_rad: not finite");
  if (!grid.contains(start))
    throw std::invalid_argument("start: cell " + cellText(start) + " is off the grid");
  try {
    sensor.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("sensor.") + e.what());
  }
}

namespace {
const SimOptions& validated(const SimOptions& options) {
  options.validate();
  return options;
}
}  // namespace

Simulator::Simulator(const std::string& urdf_path, const SimOptions& options)
    : options_(validated(options)),
      kinematics_(urdf_path,
                  PandaKinematics::basePose(options.base_position_m, options.base_yaw_rad),
                  options.ik),
      camera_(options.camera.intrinsics, options.sensor, options.noise_seed),
      world_(std::make_unique<World>()),
      cameras_(ape::cameraCells(options_.grid, options_.camera)) {
  const size_t cells = static_cast<size_t>(cameras_.size());
  cell_joints_.resize(cells);
  cell_solved_.assign(cells, false);
  joints_ = kinematics_.homeJoints();
  drawEpisodeArmError(options_.noise_seed);
  const MoveResult start = moveToCell(options_.start);
  if (!start.success) throw std::runtime_error("start: " + start.message);
}

void Simulator::reset(const GridSpec& grid, const WorldDescription& description,
                      uint64_t noise_seed, Cell2 start) {
  grid.validate();
  const CameraCells cameras = ape::cameraCells(grid, options_.camera);
  if (!cameras.contains(start))
    throw std::invalid_argument("start: cell " + cellText(start) + " is off the grid");
  auto world = std::make_unique<World>(description);  // throws before anything changes
  if (grid != options_.grid) {
    // Other cells: their joints are solved afresh; the start's now, so that an unreachable
    // start leaves everything as it was.
    std::optional<Joints> q = solveCell(grid, start);
    if (!q)
      throw std::runtime_error("start: cell " + cellText(start) +
                               " is out of the arm's reach (no IK solution within the joint "
                               "limits)");
    options_.grid = grid;
    cameras_ = cameras;
    cell_joints_.assign(static_cast<size_t>(cameras_.size()), std::nullopt);
    cell_solved_.assign(static_cast<size_t>(cameras_.size()), false);
    cell_joints_[cameras_.index(start)] = std::move(q);
    cell_solved_[cameras_.index(start)] = true;
  }
  // As the constructor's start; a refused move changes nothing (nor the arm's draws).
  const Rng arm_rng = arm_rng_;
  const Eigen::Isometry3d arm_error = arm_error_, move_error = move_error_;
  drawEpisodeArmError(noise_seed);
  const MoveResult moved = moveToCell(start);
  if (!moved.success) {
    arm_rng_ = arm_rng;
    arm_error_ = arm_error;
    move_error_ = move_error;
    throw std::runtime_error("start: " + moved.message);
  }
  options_.start = start;
  world_ = std::move(world);
  camera_.reseed(noise_seed);
}

std::optional<Joints> Simulator::solveCell(const GridSpec& grid, Cell2 cell) const {
  return kinematics_.solve(cameraPoseOverCell(grid, cell, options_.camera),
                           kinematics_.homeJoints());
}

const std::optional<Joints>& Simulator::cellJoints(Cell2 cell) {
  const size_t k = static_cast<size_t>(cameras_.index(cell));
  if (!cell_solved_[k]) {
    cell_joints_[k] = solveCell(options_.grid, cell);
    cell_solved_[k] = true;
  }
  return cell_joints_[k];
}

Simulator::~Simulator() = default;

void Simulator::setWorld(const WorldDescription& description) {
  world_ = std::make_unique<World>(description);
}

MoveResult Simulator::moveToCell(Cell2 to) {
  std::ostringstream msg;
  const GridSpec& g = options_.grid;
  if (!cameras_.contains(to)) {
    msg << "cell " << cellText(to) << " is off the " << g.width << " x " << g.height << " grid"
        << (cameras_.hasMargin() ? " and the camera's cells beyond it (" + cameras_.describe() + ")"
                                 : std::string())
        << "; staying at " << cellText(cell_);
    return {false, msg.str()};
  }
  const std::optional<Joints>& q = cellJoints(to);
  if (!q) {
    msg << "cell " << cellText(to) << " is out of the arm's reach at camera height "
        << options_.camera.height_m
        << " m (no IK solution within the joint limits); staying at " << cellText(cell_);
    return {false, msg.str()};
  }
  joints_ = *q;
  cell_ = to;
  camera_pose_ = kinematics_.forwardKinematics(joints_);
  const ArmProfile& arm = options_.sensor.arm;
  if (options_.arm_error)
    move_error_ = smallMotion(arm.repeatability_sigma_m, arm.repeatability_sigma_deg, arm_rng_);
  msg << "moved to cell " << cellText(to) << ", joint-limit margin "
      << kinematics_.limitMargin(joints_) << " rad";
  return {true, msg.str()};
}

RgbdFrame Simulator::render() {
  RgbdFrame frame = camera_.render(*world_, trueCameraPose());
  frame.camera_pose = camera_pose_;
  return frame;
}

void Simulator::drawEpisodeArmError(uint64_t noise_seed) {
  arm_rng_.reseed(Rng::derive(noise_seed, kArmStream));
  const ArmProfile& arm = options_.sensor.arm;
  arm_error_ = options_.arm_error
                   ? smallMotion(arm.hand_eye_sigma_m, arm.hand_eye_sigma_deg, arm_rng_)
                   : Eigen::Isometry3d::Identity();
  move_error_.setIdentity();
}

}  // namespace ape::sim
