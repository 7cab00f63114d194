// The camera model: which cells and voxels a camera sees, from its pose and intrinsics.
//
// Frames: the camera pose is the optical frame (REP 103: z along the viewing direction,
// x right, y down) expressed in the table frame. A pixel (u, v) covers continuous image
// coordinates [u, u+1) x [v, v+1); a point (X, Y, Z) in the optical frame with Z > 0 lands at
// (cx + fx X / Z, cy + fy Y / Z). The camera sees a cell when the centre of its top face lands
// inside the image; voxels see visibleVoxels() (faces, quadrants and occlusion).
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "active_pose_estimation/core/grid.h"

namespace ape {

struct Intrinsics {
  int width = 64;    // pixels
  int height = 64;   // pixels
  double fx = 128.0; // pixels
  double fy = 128.0;
  double cx = 32.0;
  double cy = 32.0;

  // Square pixels, principal point in the middle, horizontal field of view fov_x_rad.
  static Intrinsics fromFieldOfView(int width, int height, double fov_x_rad);
  // Throws std::invalid_argument naming the bad field.
  void validate() const;
};

struct CameraSpec {
  Intrinsics intrinsics;
  double height_m = 0.20;  // optical centre above the table top
};

// The reference camera (doc/design.md section 1): 64 x 64 px, a 5 x 5 cell footprint at 0.20 m.
CameraSpec referenceCamera(const GridSpec& grid);

// The pose of a camera above the centre of `cell` at `height_m`, looking straight down, with
// optical x = table +x and optical y = table -y.
Eigen::Isometry3d cameraPoseOverCell(const GridSpec& grid, Cell2 cell, double height_m);

// Projects a table-frame point; false when it is behind the camera or outside the image.
bool projectToImage(const Eigen::Isometry3d& camera_pose, const Intrinsics& K,
                    const Eigen::Vector3d& p_table, Eigen::Vector2d* uv = nullptr);

// The table cells whose centre (z = 0) the camera sees, by linear index, ascending.
std::vector<int> visibleCells(const GridSpec& grid, const Eigen::Isometry3d& camera_pose,
                              const Intrinsics& K);

// The voxels whose top-face centre lands in the image, ascending, ignoring occlusion.
std::vector<int> voxelsInView(const GridSpec& grid, const Eigen::Isometry3d& camera_pose,
                              const Intrinsics& K);

// The voxels the camera may see (the candidates of visibleVoxels()): every level of the
// columns of visibleCells() and of one cell around them (side faces of voxels just outside
// the table footprint can still face the camera inside the image), ascending. The pose model,
// the grid world and perception use this one set.
std::vector<int> voxelCandidates(const GridSpec& grid, const Eigen::Isometry3d& camera_pose,
                                 const Intrinsics& K);

// When a voxel counts as seen (doc/design.md section 3: a core cell has points in all four quadrants of its
// top face or of a side face, as seen by the camera).
struct VisibilityOptions {
  double min_face_area_px = 16.0;  // a face seen edge-on gives no usable points
  double min_face_width_px = 2.0;  // nor one whose image is narrower than this either way
  // A quadrant's centre must land this far inside the image: one at the very border has
  // (almost) no pixel of its own, and perception would find no point in it.
  double min_border_px = 1.0;
  // Throws std::invalid_argument naming the field ("voxels.min_face_area_px: ...").
  void validate() const;
};

// The voxels of `candidates` that the camera sees: some face turned to the camera projects
// to at least min_face_area_px pixels and min_face_width_px across, and the rays to the
// centres of its four quadrants land
// in the image, min_border_px inside its border, without passing through a voxel of
// `occluders` (linear indices; a voxel does
// not occlude itself). An empty candidate that is seen is seen empty; an occupied one is a
// core cell. Ascending order is kept.
std::vector<int> visibleVoxels(const GridSpec& grid, const Eigen::Isometry3d& camera_pose,
                               const Intrinsics& K, const std::vector<int>& candidates,
                               const std::vector<int>& occluders,
                               const VisibilityOptions& options = {});

}  // namespace ape
