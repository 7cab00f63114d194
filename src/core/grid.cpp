#include "active_pose_estimation/core/grid.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include "active_pose_estimation/core/enum_names.h"

namespace ape {

const char* toString(CellValue v) {
  switch (v) {
    case CellValue::kEmpty: return "empty";
    case CellValue::kCandidate: return "candidate";
    case CellValue::kObject: return "object";
    case CellValue::kOtherObject: return "other_object";
    case CellValue::kBlocked: return "blocked";
  }
  return "?";
}

CellValue cellValueFromString(const std::string& s) {
  return enumFromName(s,
                      {CellValue::kEmpty, CellValue::kCandidate, CellValue::kObject,
                       CellValue::kOtherObject, CellValue::kBlocked},
                      "cell value");
}

void GridSpec::validate() const {
  auto fail = [](const std::string& f, const std::string& why) {
    throw std::invalid_argument("grid." + f + ": " + why);
  };
  if (width < 1) fail("width", "must be >= 1");
  if (height < 1) fail("height", "must be >= 1");
  if (levels < 1) fail("levels", "must be >= 1");
  if (!(cell_size_m > 0.0 && std::isfinite(cell_size_m)))
    fail("cell_size_m", "must be a finite number > 0");
  // The indices are ints: a larger grid would overflow them (the models refuse far smaller
  // grids, but a scene or the simulator alone would not).
  if (static_cast<int64_t>(width) * height * levels > std::numeric_limits<int>::max())
    throw std::invalid_argument("grid: width * height * levels must be below 2^31 voxels");
}

namespace {
std::string describe(const GridSpec& g) {
  return std::to_string(g.width) + " x " + std::to_string(g.height) + " x " +
         std::to_string(g.levels) + " of " + std::to_string(g.cell_size_m) + " m";
}
}  // namespace

void requireSameGrid(const GridSpec& scene, const GridSpec& configured, const std::string& who) {
  if (scene != configured)
    throw std::invalid_argument(who + ": the scene's grid (" + describe(scene) +
                                ") is not the configuration's (" + describe(configured) + ")");
}

Grid2D::Grid2D(int width, int height, CellValue fill)
    : width_(width), height_(height), cells_(static_cast<size_t>(width) * height, fill) {}

int Grid2D::count(CellValue v) const {
  return static_cast<int>(std::count(cells_.begin(), cells_.end(), v));
}

Grid3D::Grid3D(int width, int height, int levels, CellValue fill)
    : width_(width),
      height_(height),
      levels_(levels),
      cells_(static_cast<size_t>(width) * height * levels, fill) {}

int Grid3D::count(CellValue v) const {
  return static_cast<int>(std::count(cells_.begin(), cells_.end(), v));
}

Grid2D Grid3D::level(int z) const {
  Grid2D g(width_, height_);
  for (int i = 0; i < width_ * height_; ++i) g[i] = cells_[i + width_ * height_ * z];
  return g;
}

void Grid3D::setLevel(int z, const Grid2D& g) {
  for (int i = 0; i < width_ * height_; ++i) cells_[i + width_ * height_ * z] = g[i];
}

}  // namespace ape
