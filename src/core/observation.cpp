#include "active_pose_estimation/core/observation.h"

#include <stdexcept>

#include "active_pose_estimation/core/enum_names.h"

namespace ape {

const char* toString(ObservationKind k) {
  return k == ObservationKind::kGrid ? "grid" : "binary";
}

ObservationKind observationKindFromString(const std::string& s) {
  return enumFromName(s, {ObservationKind::kGrid, ObservationKind::kBinary}, "observation");
}

void ErrorModel::validate() const {
  if (!(cell_flip_probability >= 0.0 && cell_flip_probability < 0.5))
    throw std::invalid_argument("error.cell_flip_probability: must be in [0, 0.5)");
  if (num_classes < 2) throw std::invalid_argument("error.num_classes: must be >= 2");
}

CellValue ErrorModel::report(CellValue truth, Rng& rng) const {
  if (truth == CellValue::kBlocked || !rng.bernoulli(cell_flip_probability)) return truth;
  static const CellValue kObservable[3] = {CellValue::kEmpty, CellValue::kObject,
                                           CellValue::kOtherObject};
  int k = 0;
  while (k < 3 && kObservable[k] != truth) ++k;
  if (k == 3) return truth;  // kCandidate: nothing to flip
  return kObservable[(k + 1 + rng.uniformInt(2)) % 3];
}

}  // namespace ape
