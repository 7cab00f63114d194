// What the camera's grid observation reports, predicted without rendering: the camera is over
// the centre of a cell at its height, in its orientation (CameraSpec: straight down, or tilted
// and turned), and perception puts every pixel in the table cell where its ray meets the table
// plane z = 0 (perception/perception.h). A cube standing on the table is seen in every cell
// whose pixels' rays pass through it before they reach the table: its footprint and, for a
// tall object, cells beyond it as seen from the camera (straight down, the top of a cube at
// height h lands H / (H - h) times as far from the optical axis). The ViewRaster holds, per
// cell of the view and per cube near the camera, which of the cell's pixel rays meet the cube
// (bit masks over a regular sample of the pixels), so that the object cells a view reports
// for any set of cubes are a few mask operations away.
//
// Everything is relative to the camera's cell: a cube or cell (dx, dy) is dx cells along the
// table's x and dy along y from the cell under the camera. The grid's own extent does not
// enter: the caller drops cells and cubes off its grid. A tilted camera's view need not
// contain the cell under it.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "active_pose_estimation/core/camera.h"
#include "active_pose_estimation/core/grid.h"

namespace ape {

// How a grid observation decides a cell (perception.grid / perception.binary).
struct GridDecisionRules {
  double min_cell_share = 0.3;  // a class with the most pixels and this share decides a cell
  int min_pixels_per_cell = 4;  // cells with fewer pixels are not reported
  int min_target_pixels = 12;   // binary: "target seen" at this many target pixels in view
  void validate() const;        // throws std::invalid_argument naming the field
};

class ViewRaster {
 public:
  static constexpr int kMaxSamplesPerCell = 256;
  using CellBits = std::array<uint64_t, kMaxSamplesPerCell / 64>;

  // Throws std::invalid_argument when the camera cannot serve as a grid observation's (no
  // cell of the table is in view, or it is not above the top voxel level).
  ViewRaster(const CameraSpec& camera, double cell_size_m, int levels,
             const GridDecisionRules& rules);

  // The cells a view reports (centre in the image, at least min_pixels_per_cell pixels),
  // relative to the camera's cell, in the order perception lists them (y, then x).
  const std::vector<Cell2>& reportedCells() const { return cells_; }
  int numCells() const { return static_cast<int>(cells_.size()); }
  // The index of a relative cell in reportedCells(), or -1.
  int cellIndex(Cell2 rel) const;
  // Cubes farther than this (in x or y) from the camera's cell are never seen.
  int radius() const { return radius_; }
  int levels() const { return levels_; }
  // The pixels perception counts in reported cell i, and how many of them the raster samples.
  int pixelsInCell(int i) const { return cell_pixels_[i]; }
  int samplesInCell(int i) const { return cell_samples_[i]; }
  int sampleStride() const { return stride_; }

  // The reported cells (indices into reportedCells(), ascending) in which the cubes `rel`
  // (relative offsets; z = level) are reported as object: the cubes' share of the cell's
  // pixels is at least min_cell_share. No other object occludes them. With `marginal`, also
  // the cells (ascending) whose share lies within `margin` of min_cell_share, either side.
  void objectCells(const std::vector<Cell3>& rel, std::vector<int>* out,
                   std::vector<int>* marginal = nullptr, double margin = 0.0) const;
  // Binary observation: at least min_target_pixels of the view's pixels see the cubes.
  bool targetSeen(const std::vector<Cell3>& rel) const;

  // The sampled pixel rays of reported cell i that meet the cube `rel`: zero when none or
  // when the cube is out of range.
  const CellBits* cubeBits(Cell3 rel, int i) const;

 private:
  struct CubeCell {
    int cell;  // index into cells_
    CellBits bits;
  };
  int cubeSlot(Cell3 rel) const;

  GridDecisionRules rules_;
  int stride_ = 1;
  int radius_ = 0;
  int levels_ = 0;
  std::vector<Cell2> cells_;
  int min_x_ = 0, min_y_ = 0, span_x_ = 0, span_y_ = 0;  // bounding box of cells_
  std::vector<int> cell_lookup_;                         // (x - min_x) + span_x (y - min_y) -> i
  std::vector<int> cell_pixels_, cell_samples_;
  std::vector<std::vector<CubeCell>> cubes_;  // per cube slot
};

// One ViewRaster per camera, cell size, level count and rules, shared by every model of the
// process that asks for the same (building one costs a few milliseconds). Thread-safe.
std::shared_ptr<const ViewRaster> sharedViewRaster(const CameraSpec& camera, double cell_size_m,
                                                   int levels, const GridDecisionRules& rules);

}  // namespace ape
