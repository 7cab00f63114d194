#include "active_pose_estimation/core/shared_options.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace ape {

void SharedOptions::validate() const {
  grid.validate();
  camera.validate();
  (void)viewOffsets(camera, grid.cell_size_m);  // "camera: ... above the horizon"
  // Both phases' views need it: the grid observation's raster and the voxels' faces.
  if (!(camera.height_m > grid.levels * grid.cell_size_m))
    throw std::invalid_argument("camera.height_m: must be above the top voxel level");
  error.validate();
  try {
    grid_rules.validate();
    visibility.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("perception.") + e.what());
  }
}

}  // namespace ape
