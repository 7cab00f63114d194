// The observations of both phases and the error model that relates them to the truth: the
// types perception produces, the worlds report and the models predict (Hellwig et al. §IV).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "active_pose_estimation/core/cell_value.h"
#include "active_pose_estimation/core/rng.h"

namespace ape {

enum class ObservationKind {
  kGrid,    // the w x h cells of the view, each classified by colour (the paper's method)
  kBinary,  // one bit: "the target is seen in this image" (the paper's baseline)
};
const char* toString(ObservationKind k);
ObservationKind observationKindFromString(const std::string& s);  // "grid" | "binary"

// A 2D observation. Grid kind: the classified cells of the view (cells[i], linear indices,
// has value values[i]); a cell not listed was not decided. Binary kind: target_seen only.
struct SearchObservation {
  ObservationKind kind = ObservationKind::kGrid;
  std::vector<int> cells;
  std::vector<CellValue> values;  // same length as cells
  bool target_seen = false;
};

// A 3D observation: the voxels seen (linear indices) and their classes (object = a core cell,
// empty = seen through); voxels with points that are not core cells are not listed.
struct PoseObservation {
  std::vector<int> voxels;
  std::vector<CellValue> values;  // same length as voxels
};

// The per-cell error model of observations: a cell (voxel) is reported as one of the other
// observable classes (empty, object, other_object), uniformly, with this probability; the
// binary bit is flipped with the same probability.
//
// same_colour_distractors: objects other than the target may show its colour (of another
// shape: an identical twin would be a second target), each with a free cell between it and
// any other object of that colour. In a search view a target cell the hypothesis does not
// explain is then a flip only beside its footprint (touching it, a corner counts: a
// face-connected object of another shape, an L inside a U); those farther away cost the view
// one flip at most (another object may show them). Neither phase's stop rules end on a
// hypothesis that a target report touches (search/search_model.h, pose/pose_model.h).
// false: the target is the only object of its colour (the paper's), and every unexplained
// target report is a flip.
struct ErrorModel {
  double cell_flip_probability = 0.03;
  int num_classes = 3;
  bool same_colour_distractors = false;
  void validate() const;  // throws std::invalid_argument naming the field
  // What a world reports for a cell whose true value is `truth`: with the flip probability
  // one of the other two observable classes (empty, object, other_object), uniformly;
  // `truth` otherwise, and always for a blocked cell.
  CellValue report(CellValue truth, Rng& rng) const;
};

// The error model as log-likelihood ratios against a perfect match (all <= 0; -inf for an
// error-free model, where a mismatch is impossible).
struct ErrorLogRatios {
  double miss = 0.0;          // log(P(report non-object | object) / P(report object | object))
  double false_object = 0.0;  // log(P(report object | non-object) / P(... non-object | ...))
  double binary = 0.0;        // log(P(bit wrong) / P(bit right))

  explicit ErrorLogRatios(const ErrorModel& e = ErrorModel{}) {
    const double p = e.cell_flip_probability;
    if (p == 0.0) {
      miss = false_object = binary = -std::numeric_limits<double>::infinity();
      return;
    }
    const double p_other = p / (e.num_classes - 1);
    miss = binary = std::log(p) - std::log(1.0 - p);
    false_object = std::log(p_other) - std::log(1.0 - p_other);
  }
  // The log-ratio of `missed` object cells reported otherwise and `false_objects` non-object
  // cells reported as object (0 when both are 0, also for an error-free model).
  double mismatch(int missed, int false_objects) const {
    double lr = 0.0;
    if (missed) lr += missed * miss;
    if (false_objects) lr += false_objects * false_object;
    return lr;
  }
  // The same for one view under ErrorModel::same_colour_distractors, its unexplained object
  // reports lying `beside` the hypothesis (each a flip) or `farther` from it (one flip at
  // most: another object may show them).
  double mismatchApart(int missed, int beside, int farther) const {
    return mismatch(missed, beside + std::min(farther, 1));
  }
};

}  // namespace ape
