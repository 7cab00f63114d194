// The real evidence of an episode, per cell (2D) or voxel (3D): how often it was reported as
// the target and as anything else, and whether the latest reports confirm it as the target.
// Each report is an independent draw of the error model (core/observation.h), so the counts
// give every hypothesis's log-likelihood over all reports so far, not only the latest view.
// Both models keep one of these as part of their real context.
#pragma once

#include <vector>

#include "active_pose_estimation/core/cell_value.h"
#include "active_pose_estimation/core/observation.h"

namespace ape {

template <class Mask>
class CellEvidence {
 public:
  CellEvidence() = default;
  // `confirmations`: consecutive object reports after which a cell counts as found.
  CellEvidence(int num_cells, int confirmations)
      : confirmations_(confirmations),
        n_object_(num_cells, 0),
        n_other_(num_cells, 0),
        streak_(num_cells, 0) {}

  // One report of `cell` (a decided value: not kCandidate). Returns true for an object report.
  bool report(int cell, CellValue value) {
    if (value == CellValue::kObject) {
      ++n_object_[cell];
      ++total_object_;
      if (++streak_[cell] >= confirmations_) confirmed_.set(cell);
      return true;
    }
    ++n_other_[cell];
    streak_[cell] = 0;
    confirmed_.reset(cell);
    return false;
  }

  // Cells reported as the target `confirmations` times in a row, the latest report included.
  const Mask& confirmed() const { return confirmed_; }

  // The log-likelihood ratio (against a perfect match) of all reports for a hypothesis that
  // occupies exactly `cells` (distinct linear indices): its cells reported as something else
  // are misses, object reports elsewhere are false objects.
  double logLikelihood(const std::vector<int>& cells, const ErrorLogRatios& ratios) const {
    int object_inside = 0, other_inside = 0;
    for (int c : cells) {
      object_inside += n_object_[c];
      other_inside += n_other_[c];
    }
    return ratios.mismatch(other_inside, total_object_ - object_inside);
  }
  // How often `cell` was reported as the target, and as anything else.
  int objectReports(int cell) const { return n_object_[cell]; }
  int otherReports(int cell) const { return n_other_[cell]; }

 private:
  int confirmations_ = 1;
  std::vector<int> n_object_, n_other_;
  int total_object_ = 0;
  std::vector<int> streak_;
  Mask confirmed_;
};

}  // namespace ape
