#include "active_pose_estimation/core/shape.h"

#include <algorithm>
#include <climits>
#include <queue>
#include <set>
#include <stdexcept>

#include "active_pose_estimation/core/enum_names.h"

namespace ape {

const char* toString(Placement p) { return p == Placement::kFlat ? "flat" : "upright"; }

Placement placementFromString(const std::string& s) {
  return enumFromName(s, {Placement::kFlat, Placement::kUpright}, "placement");
}

PlacementSet placementSetFromString(const std::string& s) {
  return enumFromName(s, {PlacementSet::kFlat, PlacementSet::kUpright, PlacementSet::kAny},
                      "placement");
}

const char* toString(PlacementSet p) {
  switch (p) {
    case PlacementSet::kFlat:
      return "flat";
    case PlacementSet::kUpright:
      return "upright";
    case PlacementSet::kAny:
      return "any";
  }
  return "?";
}

std::vector<Cell3> rotateYaw(const std::vector<Cell3>& cells, int quarter_turns) {
  std::vector<Cell3> out = cells;
  const int k = ((quarter_turns % 4) + 4) % 4;
  for (Cell3& c : out) {
    for (int i = 0; i < k; ++i) c = Cell3{-c.y, c.x, c.z};
  }
  int mx = INT_MAX, my = INT_MAX, mz = INT_MAX;
  for (const Cell3& c : out) {
    mx = std::min(mx, c.x);
    my = std::min(my, c.y);
    mz = std::min(mz, c.z);
  }
  for (Cell3& c : out) c = Cell3{c.x - mx, c.y - my, c.z - mz};
  std::sort(out.begin(), out.end());
  return out;
}

bool isFaceConnected(const std::vector<Cell3>& cells) {
  if (cells.empty()) return false;
  std::set<Cell3> all(cells.begin(), cells.end());
  std::set<Cell3> seen{cells.front()};
  std::queue<Cell3> todo;
  todo.push(cells.front());
  const int d[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  while (!todo.empty()) {
    const Cell3 c = todo.front();
    todo.pop();
    for (const auto& o : d) {
      const Cell3 n{c.x + o[0], c.y + o[1], c.z + o[2]};
      if (all.count(n) && seen.insert(n).second) todo.push(n);
    }
  }
  return seen.size() == all.size();
}

Shape::Shape(std::string name, std::vector<std::string> glyph)
    : name_(std::move(name)), glyph_(std::move(glyph)) {
  const std::string where = "object '" + name_ + "': glyph: ";
  if (name_.empty()) throw std::invalid_argument("object: name: must not be empty");
  if (glyph_.empty()) throw std::invalid_argument(where + "has no rows");
  if (static_cast<int>(glyph_.size()) > kMaxGlyphSize)
    throw std::invalid_argument(where + "more than 5 rows");
  const size_t w = glyph_.front().size();
  const int rows = static_cast<int>(glyph_.size());
  for (int r = 0; r < rows; ++r) {
    const std::string& row = glyph_[r];
    if (row.size() != w)
      throw std::invalid_argument(where + "row " + std::to_string(r + 1) +
                                  " has a different length than row 1");
    if (static_cast<int>(row.size()) > kMaxGlyphSize || row.empty())
      throw std::invalid_argument(where + "rows must have 1 to 5 characters");
    for (size_t c = 0; c < row.size(); ++c) {
      if (row[c] == '#') {
        glyph_cells_.push_back(Cell2{static_cast<int>(c), rows - 1 - r});
      } else if (row[c] != '.') {
        throw std::invalid_argument(where + "row " + std::to_string(r + 1) +
                                    " has '" + std::string(1, row[c]) +
                                    "' (only '#' and '.' are allowed)");
      }
    }
  }
  if (glyph_cells_.empty()) throw std::invalid_argument(where + "has no '#' cell");

  std::vector<Cell3> flat, upright;
  for (const Cell2& g : glyph_cells_) {
    flat.push_back(Cell3{g.x, g.y, 0});
    upright.push_back(Cell3{g.x, 0, g.y});
  }
  if (!isFaceConnected(flat)) throw std::invalid_argument(where + "is not face-connected");
  for (int p = 0; p < 2; ++p) {
    for (int k = 0; k < 4; ++k) {
      Orientation o;
      o.placement = p == 0 ? Placement::kFlat : Placement::kUpright;
      o.yaw_quarter_turns = k;
      o.cells = rotateYaw(p == 0 ? flat : upright, k);
      for (const Cell3& c : o.cells) {
        o.extent.x = std::max(o.extent.x, c.x + 1);
        o.extent.y = std::max(o.extent.y, c.y + 1);
        o.extent.z = std::max(o.extent.z, c.z + 1);
      }
      orientations_.push_back(std::move(o));
    }
  }
  for (int i = 0; i < kNumOrientations; ++i) {
    canonical_[i] = i;
    for (int j = 0; j < i; ++j)
      if (orientations_[j].cells == orientations_[i].cells) {
        canonical_[i] = j;
        break;
      }
  }
}

std::vector<int> Shape::distinctOrientations(PlacementSet set) const {
  std::vector<int> out;
  bool kept[kNumOrientations] = {};  // per canonical orientation
  for (int o : orientationIndices(set)) {
    if (kept[canonical_[o]]) continue;
    kept[canonical_[o]] = true;
    out.push_back(o);
  }
  return out;
}

std::vector<int> Shape::orientationIndices(PlacementSet set) {
  switch (set) {
    case PlacementSet::kFlat: return {0, 1, 2, 3};
    case PlacementSet::kUpright: return {4, 5, 6, 7};
    case PlacementSet::kAny: return {0, 1, 2, 3, 4, 5, 6, 7};
  }
  return {};
}

}  // namespace ape
