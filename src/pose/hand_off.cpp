#include "active_pose_estimation/pose/hand_off.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <unordered_map>

namespace ape {

BeliefHandOff makeHandOff(const SearchModel& model, const pomcp::Belief<SearchState>& belief) {
  BeliefHandOff h;
  h.object = model.poses().size() ? model.poses()[0].pose.object : "";
  h.grid = model.options().grid;
  h.map = model.map();
  h.agent = model.agentCell();
  for (size_t i = 0; i < belief.particles.size(); ++i)
    h.particles.push_back({belief.weights[i], model.poses()[belief.particles[i].hypothesis].pose});
  return h;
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
  CellMask empty;
  for (int i = 0; i < handoff.map.size(); ++i)
    if (handoff.map[i] == CellValue::kEmpty) empty.set(i);
  const ErrorLogRatios ratios(error);
  std::vector<double> out(poses.size(), 0.0);
  for (int h = 0; h < poses.size(); ++h)
    out[h] = ratios.mismatch((poses[h].footprint & empty).count(), 0);
  return out;
}

}  // namespace ape
