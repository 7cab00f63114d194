// Dense 2D and 3D grids of cell values over the table (doc/design.md sections 1, 9).
//
// The table frame has its origin at the outer corner of cell (0, 0), x and y along the grid,
// z up. Cell (x, y) covers [x c, (x+1) c) x [y c, (y+1) c) with c = cell_size_m; voxel level z
// covers [z c, (z+1) c). Linear indices: x + width * y (+ width * height * z).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "active_pose_estimation/core/cell_value.h"

namespace ape {

struct Cell2 {
  int x = 0;
  int y = 0;
  friend bool operator==(const Cell2& a, const Cell2& b) { return a.x == b.x && a.y == b.y; }
  friend bool operator!=(const Cell2& a, const Cell2& b) { return !(a == b); }
};

struct Cell3 {
  int x = 0;
  int y = 0;
  int z = 0;
  friend bool operator==(const Cell3& a, const Cell3& b) {
    return a.x == b.x && a.y == b.y && a.z == b.z;
  }
  friend bool operator!=(const Cell3& a, const Cell3& b) { return !(a == b); }
  friend bool operator<(const Cell3& a, const Cell3& b) {
    if (a.z != b.z) return a.z < b.z;
    if (a.y != b.y) return a.y < b.y;
    return a.x < b.x;
  }
};

// The size of the discretised work area.
struct GridSpec {
  int width = 20;            // cells along table x
  int height = 20;           // cells along table y
  int levels = 5;            // voxel levels along table z (pose estimation)
  double cell_size_m = 0.02; // edge of a cell and of an object's cube

  int numCells() const { return width * height; }
  int numVoxels() const { return width * height * levels; }
  bool contains(Cell2 c) const { return c.x >= 0 && c.y >= 0 && c.x < width && c.y < height; }
  bool contains(Cell3 c) const {
    return c.x >= 0 && c.y >= 0 && c.z >= 0 && c.x < width && c.y < height && c.z < levels;
  }
  int index(Cell2 c) const { return c.x + width * c.y; }
  int index(Cell3 c) const { return c.x + width * (c.y + height * c.z); }
  Cell2 cell2(int index) const { return {index % width, index / width}; }
  Cell3 cell3(int index) const {
    return {index % width, (index / width) % height, index / (width * height)};
  }
  // Centre of a cell on the table top (z = 0), table frame, metres.
  Eigen::Vector3d cellCentre(Cell2 c) const {
    return {(c.x + 0.5) * cell_size_m, (c.y + 0.5) * cell_size_m, 0.0};
  }
  // The cell of the grid that holds the table-frame point's (x, y) (z is ignored), or nullopt
  // when it lies off the grid or is not finite. Cells are half-open: x = width * cell_size_m
  // is off the grid.
  std::optional<Cell2> cellAt(double x, double y) const {
    const double fx = std::floor(x / cell_size_m), fy = std::floor(y / cell_size_m);
    if (!(fx >= 0.0 && fx < width && fy >= 0.0 && fy < height)) return std::nullopt;  // NaN too
    return Cell2{static_cast<int>(fx), static_cast<int>(fy)};
  }
  std::optional<Cell2> cellAt(const Eigen::Vector3d& p) const { return cellAt(p.x(), p.y()); }
  // Centre of a voxel, table frame, metres.
  Eigen::Vector3d voxelCentre(Cell3 c) const {
    return {(c.x + 0.5) * cell_size_m, (c.y + 0.5) * cell_size_m, (c.z + 0.5) * cell_size_m};
  }
  // Throws std::invalid_argument naming the bad field.
  void validate() const;
  friend bool operator==(const GridSpec& a, const GridSpec& b) {
    return a.width == b.width && a.height == b.height && a.levels == b.levels &&
           a.cell_size_m == b.cell_size_m;
  }
  friend bool operator!=(const GridSpec& a, const GridSpec& b) { return !(a == b); }
};

// Throws std::invalid_argument "<who>: the scene's grid (W x H x L of C m) is not the
// configuration's (...)" unless the two are equal: a world of one grid cannot serve models of
// another.
void requireSameGrid(const GridSpec& scene, const GridSpec& configured, const std::string& who);

// A 2D map of cell values, row-major (index = x + width * y).
class Grid2D {
 public:
  Grid2D() = default;
  Grid2D(int width, int height, CellValue fill = CellValue::kCandidate);

  int width() const { return width_; }
  int height() const { return height_; }
  int size() const { return static_cast<int>(cells_.size()); }
  bool contains(Cell2 c) const { return c.x >= 0 && c.y >= 0 && c.x < width_ && c.y < height_; }
  CellValue at(Cell2 c) const { return cells_[c.x + width_ * c.y]; }
  CellValue& at(Cell2 c) { return cells_[c.x + width_ * c.y]; }
  CellValue operator[](int i) const { return cells_[i]; }
  CellValue& operator[](int i) { return cells_[i]; }
  int count(CellValue v) const;
  const std::vector<CellValue>& data() const { return cells_; }

 private:
  int width_ = 0;
  int height_ = 0;
  std::vector<CellValue> cells_;
};

// A 3D map of voxel values (index = x + width * (y + height * z)).
class Grid3D {
 public:
  Grid3D() = default;
  Grid3D(int width, int height, int levels, CellValue fill = CellValue::kCandidate);

  int width() const { return width_; }
  int height() const { return height_; }
  int levels() const { return levels_; }
  int size() const { return static_cast<int>(cells_.size()); }
  bool contains(Cell3 c) const {
    return c.x >= 0 && c.y >= 0 && c.z >= 0 && c.x < width_ && c.y < height_ && c.z < levels_;
  }
  CellValue at(Cell3 c) const { return cells_[c.x + width_ * (c.y + height_ * c.z)]; }
  CellValue& at(Cell3 c) { return cells_[c.x + width_ * (c.y + height_ * c.z)]; }
  CellValue operator[](int i) const { return cells_[i]; }
  CellValue& operator[](int i) { return cells_[i]; }
  int count(CellValue v) const;
  // Level z as a 2D grid.
  Grid2D level(int z) const;
  void setLevel(int z, const Grid2D& g);

 private:
  int width_ = 0;
  int height_ = 0;
  int levels_ = 0;
  std::vector<CellValue> cells_;
};

}  // namespace ape
