// The error rates a sensor profile gives perception, measured on rendered frames against the
// ground truth (ape_calibrate, and test_perception's bound on them): what the beliefs'
// error model (the configuration's error.cell_flip_probability) should assume for it.
#pragma once

#include <cstdint>
#include <string>
#include <utility>

#include "active_pose_estimation/core/object_library.h"
#include "active_pose_estimation/core/shared_options.h"
#include "active_pose_estimation/perception/perception.h"
#include "active_pose_estimation/sim/sensor_profile.h"

namespace ape {

struct ErrorRates {
  long cells = 0, cells_wrong = 0;    // grid observations: reported cells, and wrong ones
  long voxels = 0, voxels_wrong = 0;  // voxel observations: reported voxels, and wrong ones
  int binary_tp = 0, binary_fp = 0, binary_fn = 0, binary_tn = 0;  // the binary detector
  double cellErrorRate() const { return cells ? double(cells_wrong) / cells : 0.0; }
  double voxelErrorRate() const { return voxels ? double(voxels_wrong) / voxels : 0.0; }
};

struct CalibrationSpec {
  int scenes = 40;           // random scenes: each letter in turn, any placement, two
                             // distractors, one obstacle; each scene a new episode of the
                             // camera (its light and colour shifts drawn anew)
  int views_per_scene = 12;  // half of them near the target
  uint64_t seed = 1;
};

// Renders `spec.scenes` random scenes on shared.grid with the camera of `shared` under
// `sensor` (no arm errors) and compares every grid observation's cells with what the grid
// world's noiseless camera reports from the same pose (GridWorld::exact: a pixel-exact ray
// cast of the scene's boxes), the binary detector with its binary one, and every voxel
// observation's voxels with the truth (a blocked voxel is other_object: dark grey).
ErrorRates measureErrorRates(const sim::SensorProfile& sensor, const SharedOptions& shared,
                             const perception::PerceptionOptions& perception,
                             const ObjectLibrary& lib, const std::string& urdf_path,
                             const CalibrationSpec& spec);

// The 95 % Wilson interval of k successes in n (n <= 0: [0, 1]).
std::pair<double, double> wilsonInterval(long k, long n);

// The flip probability to assume for measured rates: the upper end of the 95 % (Wilson)
// interval of the larger of the two, so that other scenes of the same sensor stay within
// it, rounded up to 0.005 and at least 0.01 (a belief that trusts a sensor more than that is
// one outlier from a wrong pose).
double assumedFlipProbability(const ErrorRates& rates);

// A profile file's text with its `model:` section (the top-level key and the lines under it)
// replaced by `block`, or `block` appended when it has none; every other line, comments
// included, is kept (ape_calibrate --write).
std::string withModelBlock(const std::string& text, const std::string& block);

}  // namespace ape
