// The value of one map cell or voxel (doc/design.md section 3).
#pragma once

#include <cstdint>
#include <string>

namespace ape {

enum class CellValue : uint8_t {
  kEmpty = 0,        // observed, nothing there
  kCandidate = 1,    // not observed yet: the object may be here
  kObject = 2,       // observed as the target object
  kOtherObject = 3,  // observed as something that is not the target (a distractor)
  kBlocked = 4,      // cannot be seen from the current view, or cannot be entered
};

inline constexpr int kNumCellValues = 5;

const char* toString(CellValue v);
// Parses "empty", "candidate", "object", "other_object", "blocked"; throws on anything else.
CellValue cellValueFromString(const std::string& s);

}  // namespace ape
