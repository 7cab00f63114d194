// The belief hand-off from the search to the pose estimation as a message (BeliefArray), both
// ways; the message is checked field by field before it is trusted (a fuzzing surface:
// test/fuzz/fuzz_belief.cpp).
//
// Frame: `table` (origin at the outer corner of cell (0, 0), x and y along the grid, z up).
// Weights are normalised shares.
#pragma once

#include <std_msgs/Header.h>

#include "active_pose_estimation/BeliefArray.h"
#include "active_pose_estimation/pose/hand_off.h"

namespace ape_nodes {

/// The hand-off as a message: header as given (frame `table`), the map as uint8 CellValue
/// (index x + grid_width * y), the agent cell, one Particle per hand-off particle.
active_pose_estimation::BeliefArray toBeliefArray(const ape::BeliefHandOff& handoff,
                                                  const std_msgs::Header& header);

/// The message as a hand-off, exactly inverting toBeliefArray. Throws std::invalid_argument
/// with a message naming the field for a malformed message: empty object, zero or
/// non-positive grid size, non-finite or non-positive cell size, map size != width * height,
/// a map value > 4, agent off the grid, zero particles, an orientation > 7, a weight that is
/// NaN, infinite or negative, or weights summing to zero.
ape::BeliefHandOff fromBeliefArray(const active_pose_estimation::BeliefArray& msg);

}  // namespace ape_nodes
