// libFuzzer target: a BeliefArray from the wire, as the pose estimation node takes it
// (pose_estimation_node_class.cpp, start()): roscpp's deserialisation of the bytes, then
// fromBeliefArray, validateHandOff against the shipped library and configuration, and the
// 3D belief and prior the pose phase starts from (handOffBelief, footprintLogPrior, as
// PoseEpisode calls them, on a pose space built once per object). Refused:
// std::invalid_argument from the checks, std::runtime_error from handOffBelief (a belief no
// 3D pose explains). Anything else is a finding.
#include "fuzz_common.h"

#include "active_pose_estimation/BeliefArray.h"
#include "active_pose_estimation/nodes/belief_message.h"
#include "active_pose_estimation/pose/hand_off.h"
#include "active_pose_estimation/pose/pose_model.h"

#include <cmath>
#include <map>
#include <memory>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const ape::ObjectLibrary& lib = ape_fuzz::library();
  const ape::Configuration& config = ape_fuzz::configuration();
  active_pose_estimation::BeliefArray msg;
  if (!ape_fuzz::deserialize<active_pose_estimation::BeliefArray_>(data, size, &msg)) return 0;
  ape::BeliefHandOff h;
  try {
    h = ape_nodes::fromBeliefArray(msg);
    ape::validateHandOff(h, lib, config.shared.grid);
  } catch (const std::invalid_argument&) {
    return 0;
  }
  static std::map<std::string, std::unique_ptr<ape::PoseSpace3D>> spaces;
  std::unique_ptr<ape::PoseSpace3D>& poses = spaces[h.object];
  if (!poses)
    poses = std::make_unique<ape::PoseSpace3D>(lib.get(h.object), config.pose.placement,
                                               config.shared.grid, std::vector<ape::Cell2>{});
  const std::vector<double> prior = ape::footprintLogPrior(h, *poses, config.shared.error);
  APE_FUZZ_CHECK(static_cast<int>(prior.size()) == poses->size());
  try {
    const auto belief = ape::handOffBelief(h, *poses, config.shared.grid.index(h.agent));
    APE_FUZZ_CHECK(!belief.particles.empty());
    APE_FUZZ_CHECK(belief.particles.size() == belief.weights.size());
    double sum = 0.0;
    for (size_t i = 0; i < belief.weights.size(); ++i) {
      APE_FUZZ_CHECK(belief.weights[i] >= 0.0 && std::isfinite(belief.weights[i]));
      APE_FUZZ_CHECK(belief.particles[i].hypothesis >= 0 &&
                     belief.particles[i].hypothesis < poses->size());
      sum += belief.weights[i];
    }
    APE_FUZZ_CHECK(std::abs(sum - 1.0) < 1e-6);
  } catch (const std::runtime_error&) {
  }
  return 0;
}
