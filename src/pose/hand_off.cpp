#include "active_pose_estimation/pose/hand_off.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <unordered_map>

namespace ape {

BeliefHandOff makeHandOff(const SearchModel& model, const pomcp::Belief<SearchState>& belief) {
  BeliefHandOff h;
  h.object = model.poses().size() ? model.poses()[0].pose.object : "";
  h.grid = model.grid();
  h.map = model.map();
  h.agent = model.agentCell();
  for (size_t i = 0; i < belief.particles.size(); ++i)
    h.particles.push_back({belief.weights[i], model.poses()[belief.particles[i].hypothesis].pose});
  return h;
}

void validateHandOff(const BeliefHandOff& h, const ObjectLibrary& lib, const GridSpec& grid) {
  auto fail = [](const std::string& field, const std::string& why) {
    throw std::invalid_argument("hand-off: " + field + ": " + why);
  };
  if (!lib.contains(h.object)) fail("object", "'" + h.object + "' is not in the object library");
  if (h.grid.width != grid.width || h.grid.height != grid.height || h.grid.levels != grid.levels ||
      !(std::abs(h.grid.cell_size_m - grid.cell_size_m) <= 1e-9))
    fail("grid", std::to_string(h.grid.width) + " x " + std::to_string(h.grid.height) + " x " +
                     std::to_string(h.grid.levels) + " cells of " +
                     std::to_string(h.grid.cell_size_m) + " m, the configuration's is " +
                     std::to_string(grid.width) + " x " + std::to_string(grid.height) + " x " +
                     std::to_string(grid.levels) + " of " + std::to_string(grid.cell_size_m));
  if (h.map.width() != grid.width || h.map.height() != grid.height)
    fail("map", "its size is not the grid's");
  // The search may end with a tilted camera beyond the table's edge (CameraCells).
  if (!CameraCells::nearGrid(grid, h.agent))
    fail("agent", "more than " + std::to_string(CameraCells::kMaxMargin) + " cells off the grid");
  if (h.particles.empty()) fail("particles", "none");
  if (h.particles.size() > kMaxHandOffParticles)
    fail("particles", std::to_string(h.particles.size()) + " particles, at most " +
                          std::to_string(kMaxHandOffParticles) + " are accepted");
  double sum = 0.0;
  for (size_t i = 0; i < h.particles.size(); ++i) {
    const HandOffParticle& p = h.particles[i];
    const std::string name = "particles[" + std::to_string(i) + "]";
    if (p.pose.object != h.object) fail(name + ".object", "not the hand-off's object");
    if (p.pose.orientation < 0 || p.pose.orientation >= Shape::kNumOrientations)
      fail(name + ".orientation", std::to_string(p.pose.orientation) + " is not 0..7");
    if (!(p.weight >= 0.0) || !std::isfinite(p.weight))
      fail(name + ".weight", "must be finite and >= 0");
    for (const Cell3& v : p.pose.voxels(lib))
      if (v.x < 0 || v.y < 0 || v.z < 0 || v.x >= grid.width || v.y >= grid.height ||
          v.z >= grid.levels)
        fail(name + ".anchor", "(" + std::to_string(p.pose.anchor.x) + ", " +
                                   std::to_string(p.pose.anchor.y) + ") with orientation " +
                                   std::to_string(p.pose.orientation) +
                                   " puts the object off the grid");
    sum += p.weight;
  }
  if (!(sum > 0.0) || !std::isfinite(sum)) fail("particles", "the weights sum to 0 (or overflow)");
}

pomcp::Belief<PoseState> handOffBelief(const BeliefHandOff& handoff, const PoseSpace3D& poses,
                                       int agent_index) {
  std::unordered_map<uint64_t, std::vector<int>> by_footprint;
  for (int i = 0; i < poses.size(); ++i) by_footprint[poses[i].footprint.hash()].push_back(i);
  pomcp::Belief<PoseState> out;
  if (poses.size() == 0) throw std::runtime_error("hand-off: empty pose space");
  for (const HandOffParticle& p : handoff.particles) {
    if (!(p.weight > 0.0) || !std::isfinite(p.weight)) continue;
    if (p.pose.orientation < 0 || p.pose.orientation >= Shape::kNumOrientations)
      throw std::invalid_argument("hand-off: orientation out of range");
    // The footprint of the 2D pose: the 3D pose with the same anchor and orientation has it.
    const int same = poses.find(p.pose);
    if (same < 0) continue;  // a pose the 3D space does not admit (another placement set)
    const CellMask& fp = poses[same].footprint;
    const auto it = by_footprint.find(fp.hash());
    if (it == by_footprint.end()) continue;
    const double w = p.weight / it->second.size();
    for (int h : it->second) {
      if (poses[h].footprint != fp) continue;  // a hash collision
      PoseState s;
      s.hypothesis = h;
      s.agent = agent_index;
      out.particles.push_back(s);
      out.weights.push_back(w);
    }
  }
  if (out.particles.empty())
    throw std::runtime_error("hand-off: no 3D pose casts any footprint of the search's belief");
  double sum = 0.0;
  for (double w : out.weights) sum += w;
  for (double& w : out.weights) w /= sum;
  return out;
}

std::vector<double> footprintLogPrior(const BeliefHandOff& handoff, const PoseSpace3D& poses,
                                      const ErrorModel& error) {
  // A cell the search saw empty has no object standing in it (its pixels reached the table);
  // a cell it saw as the target may be the footprint or, for a tall object, a cell its top
  // appears in, and a cell seen as something else may hide it: neither tells against a pose.
  // A pose on a blocked cell (an obstacle, or an object the search ruled out) is impossible.
  CellMask empty, blocked;
  for (int i = 0; i < handoff.map.size(); ++i) {
    if (handoff.map[i] == CellValue::kEmpty) empty.set(i);
    if (handoff.map[i] == CellValue::kBlocked) blocked.set(i);
  }
  const ErrorLogRatios ratios(error);
  std::vector<double> out(poses.size(), 0.0);
  for (int h = 0; h < poses.size(); ++h)
    out[h] = poses[h].footprint.intersects(blocked)
                 ? -std::numeric_limits<double>::infinity()
                 : ratios.mismatch((poses[h].footprint & empty).count(), 0);
  return out;
}

}  // namespace ape
