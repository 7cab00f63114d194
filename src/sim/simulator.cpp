#include "active_pose_estimation/sim/simulator.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace ape::sim {

void SimOptions::validate() const {
  if (grid_width <= 0) throw std::invalid_argument("grid_width: must be > 0");
  if (grid_height <= 0) throw std::invalid_argument("grid_height: must be > 0");
  if (!(cell_size_m > 0.0) || !std::isfinite(cell_size_m))
    throw std::invalid_argument("cell_size_m: must be > 0");
  if (!(camera_height_m > 0.0) || !std::isfinite(camera_height_m))
    throw std::invalid_argument("camera_height_m: must be > 0");
  if (!base_position_m.allFinite()) throw std::invalid_argument("base_position_m: not finite");
  if (!std::isfinite(base_yaw_rad)) throw std::invalid_argument("base_yaw_rad: not finite");
  if (start_i < 0 || start_i >= grid_width)
    throw std::invalid_argument("start_i: must be in [0, grid_width)");
  if (start_j < 0 || start_j >= grid_height)
    throw std::invalid_argument("start_j: must be in [0, grid_height)");
  try {
    intrinsics.validate();  // ape::Intrinsics (core): "camera.<field>: ..."
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("intrinsics: ") + e.what());
  }
  noise.validate();
  shading.validate();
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
      camera_(options.intrinsics, options.noise, options.shading),
      world_(std::make_unique<World>()) {
  const size_t cells = static_cast<size_t>(options_.grid_width) * options_.grid_height;
  cell_joints_.resize(cells);
  cell_solved_.assign(cells, false);
  joints_ = kinematics_.homeJoints();
  const MoveResult start = moveToCell(options_.start_i, options_.start_j);
  if (!start.success) throw std::runtime_error("start_i/start_j: " + start.message);
}

void Simulator::reset(const WorldDescription& description, uint64_t noise_seed, int start_i,
                      int start_j) {
  if (!onGrid(start_i, start_j))
    throw std::invalid_argument("start_i/start_j: cell (" + std::to_string(start_i) + ", " +
                                std::to_string(start_j) + ") is off the grid");
  auto world = std::make_unique<World>(description);  // throws before anything changes
  // As the constructor's start; a refused move changes nothing.
  const MoveResult start = moveToCell(start_i, start_j);
  if (!start.success) throw std::runtime_error("start_i/start_j: " + start.message);
  world_ = std::move(world);
  camera_.reseed(noise_seed);
}

const std::optional<Joints>& Simulator::cellJoints(int i, int j) {
  const size_t k = static_cast<size_t>(j) * options_.grid_width + i;
  if (!cell_solved_[k]) {
    const Eigen::Vector2d c = cellCenter(i, j);
    cell_joints_[k] = kinematics_.solveCameraOver(c.x(), c.y(), options_.camera_height_m,
                                                  kinematics_.homeJoints());
    cell_solved_[k] = true;
  }
  return cell_joints_[k];
}

Simulator::~Simulator() = default;

void Simulator::setWorld(const WorldDescription& description) {
  world_ = std::make_unique<World>(description);
}

Eigen::Vector2d Simulator::cellCenter(int i, int j) const {
  return Eigen::Vector2d((i + 0.5) * options_.cell_size_m, (j + 0.5) * options_.cell_size_m);
}

bool Simulator::onGrid(int i, int j) const {
  return i >= 0 && i < options_.grid_width && j >= 0 && j < options_.grid_height;
}

MoveResult Simulator::moveToCell(int i, int j) {
  std::ostringstream msg;
  if (!onGrid(i, j)) {
    msg << "cell (" << i << ", " << j << ") is off the " << options_.grid_width << " x "
        << options_.grid_height << " grid; staying at (" << cell_.i << ", " << cell_.j << ")";
    return {false, msg.str()};
  }
  const std::optional<Joints>& q = cellJoints(i, j);
  if (!q) {
    msg << "cell (" << i << ", " << j << ") is out of the arm's reach at camera height "
        << options_.camera_height_m << " m (no IK solution within the joint limits); staying at ("
        << cell_.i << ", " << cell_.j << ")";
    return {false, msg.str()};
  }
  joints_ = *q;
  cell_ = {i, j};
  camera_pose_ = kinematics_.forwardKinematics(joints_);
  msg << "moved to cell (" << i << ", " << j << "), joint-limit margin "
      << kinematics_.limitMargin(joints_) << " rad";
  return {true, msg.str()};
}

RgbdFrame Simulator::render() { return camera_.render(*world_, camera_pose_); }

}  // namespace ape::sim
