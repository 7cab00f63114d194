#include "active_pose_estimation/nodes/belief_message.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace ape_nodes {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("BeliefArray: " + what);
}

}  // namespace

active_pose_estimation::BeliefArray toBeliefArray(const ape::BeliefHandOff& h,
                                                  const std_msgs::Header& header) {
  active_pose_estimation::BeliefArray msg;
  msg.header = header;
  msg.object = h.object;
  msg.grid_width = static_cast<uint32_t>(h.grid.width);
  msg.grid_height = static_cast<uint32_t>(h.grid.height);
  msg.grid_levels = static_cast<uint32_t>(h.grid.levels);
  msg.cell_size_m = h.grid.cell_size_m;
  msg.map.resize(h.map.size());
  for (int i = 0; i < h.map.size(); ++i) msg.map[i] = static_cast<uint8_t>(h.map[i]);
  msg.agent_x = h.agent.x;
  msg.agent_y = h.agent.y;
  msg.particles.reserve(h.particles.size());
  for (const ape::HandOffParticle& p : h.particles) {
    active_pose_estimation::Particle q;
    q.weight = p.weight;
    q.anchor_x = p.pose.anchor.x;
    q.anchor_y = p.pose.anchor.y;
    q.orientation = static_cast<uint8_t>(p.pose.orientation);
    msg.particles.push_back(q);
  }
  return msg;
}

ape::BeliefHandOff fromBeliefArray(const active_pose_estimation::BeliefArray& msg) {
  require(!msg.object.empty(), "object is empty");
  require(msg.grid_width > 0 && msg.grid_height > 0 && msg.grid_levels > 0,
          "grid_width, grid_height and grid_levels must be > 0");
  require(msg.grid_width <= 1000 && msg.grid_height <= 1000 && msg.grid_levels <= 1000,
          "grid size above 1000 cells");
  require(std::isfinite(msg.cell_size_m) && msg.cell_size_m > 0.0,
          "cell_size_m must be finite and > 0");
  const size_t cells = static_cast<size_t>(msg.grid_width) * msg.grid_height;
  require(msg.map.size() == cells, "map has " + std::to_string(msg.map.size()) +
                                       " values, grid_width * grid_height is " +
                                       std::to_string(cells));
  require(!msg.particles.empty(), "no particles");

  ape::BeliefHandOff h;
  h.object = msg.object;
  h.grid.width = static_cast<int>(msg.grid_width);
  h.grid.height = static_cast<int>(msg.grid_height);
  h.grid.levels = static_cast<int>(msg.grid_levels);
  h.grid.cell_size_m = msg.cell_size_m;
  h.map = ape::Grid2D(h.grid.width, h.grid.height);
  for (size_t i = 0; i < cells; ++i) {
    require(msg.map[i] < ape::kNumCellValues,
            "map[" + std::to_string(i) + "] = " + std::to_string(msg.map[i]) +
                " is not a cell value (0..4)");
    h.map[static_cast<int>(i)] = static_cast<ape::CellValue>(msg.map[i]);
  }
  h.agent = ape::Cell2{msg.agent_x, msg.agent_y};
  require(ape::CameraCells::nearGrid(h.grid, h.agent),
          "agent cell (" + std::to_string(msg.agent_x) + ", " + std::to_string(msg.agent_y) +
              ") is more than " + std::to_string(ape::CameraCells::kMaxMargin) +
              " cells off the grid");
  double sum = 0.0;
  h.particles.reserve(msg.particles.size());
  for (size_t i = 0; i < msg.particles.size(); ++i) {
    const auto& q = msg.particles[i];
    const std::string name = "particles[" + std::to_string(i) + "]";
    require(q.orientation < ape::Shape::kNumOrientations,
            name + ".orientation = " + std::to_string(q.orientation) + " is not 0..7");
    require(std::isfinite(q.weight) && q.weight >= 0.0,
            name + ".weight must be finite and >= 0");
    ape::HandOffParticle p;
    p.weight = q.weight;
    p.pose.object = msg.object;
    p.pose.orientation = q.orientation;
    p.pose.anchor = ape::Cell2{q.anchor_x, q.anchor_y};
    sum += q.weight;
    h.particles.push_back(p);
  }
  require(sum > 0.0, "the particle weights sum to 0");
  return h;
}

}  // namespace ape_nodes
