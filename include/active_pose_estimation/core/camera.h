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
#include "active_pose_estimation/core/grid_moves.h"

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

// A camera as the models see it: its intrinsics, and where it is relative to the cell it is
// over. Its optical centre is always above the cell's centre at height_m; its orientation is
// the same over every cell. With tilt_deg = yaw_deg = 0 it looks straight down with optical
// x = table +x and optical y = table -y. yaw_deg turns it about the vertical (counter-clockwise
// seen from above: at 90, optical x = table +y); tilt_deg then pitches its optical axis about
// its own x axis towards the top of its image (table +y at yaw 0), so that the footprint moves
// that way, tan(tilt) x height_m from the cell.
struct CameraSpec {
  Intrinsics intrinsics;
  double height_m = 0.20;  // optical centre above the table top
  double tilt_deg = 0.0;   // [0, kMaxTiltDeg]
  double yaw_deg = 0.0;    // (-360, 360)

  static constexpr double kMaxTiltDeg = 45.0;
  // The optical frame's axes in the table frame (columns: x, y, z).
  Eigen::Matrix3d orientation() const;
  // Throws std::invalid_argument naming the field ("camera.tilt_deg: ...").
  void validate() const;
};

// The tilt and yaw of a camera orientation (optical frame in the table frame, as
// CameraSpec::orientation() gives it), and what is left over: the angle, in degrees, between
// `R` and the orientation of that tilt and yaw (a roll about the optical axis, which a
// CameraSpec cannot describe). Straight down, the yaw is read from the optical x axis.
struct CameraAngles {
  double tilt_deg = 0.0;
  double yaw_deg = 0.0;
  double residual_deg = 0.0;
};
CameraAngles cameraAngles(const Eigen::Matrix3d& R);

// The reference camera (doc/design.md section 1): 64 x 64 px, a 5 x 5 cell footprint at 0.20 m.
CameraSpec referenceCamera(const GridSpec& grid);

// The pose of `camera` over the table point (x_m, y_m): at its height, in its orientation.
Eigen::Isometry3d cameraPoseAt(double x_m, double y_m, const CameraSpec& camera);
// ... over the centre of `cell`.
Eigen::Isometry3d cameraPoseOverCell(const GridSpec& grid, Cell2 cell, const CameraSpec& camera);

// The cells whose centre lands in the image of `camera` over a cell, relative to that cell
// ((dx, dy): dx cells along the table's x), ascending by y, then x. Throws
// std::invalid_argument when a corner of the image does not look down onto the table within
// 64 cells (a tilt plus half field of view near the horizon).
std::vector<Cell2> viewOffsets(const CameraSpec& camera, double cell_size_m);

// The cells `camera` may be over on `grid` (CameraCells): the table's, and a margin beyond
// its edges with which every table cell's centre is in some view, grown one cell at a time
// on the side that brings the most cells into view (so no side's margin can lose a cell).
// Looking straight down (the cell under the camera in view), the table's own. Throws
// std::invalid_argument when no margin of up to CameraCells::kMaxMargin cells does.
CameraCells cameraCells(const GridSpec& grid, const CameraSpec& camera);

// Projects a table-frame point; false when it is behind the camera or outside the image.
bool projectToImage(const Eigen::Isometry3d& camera_pose, const Intrinsics& K,
                    const Eigen::Vector3d& p_table, Eigen::Vector2d* uv = nullptr);

// The table cells whose centre (z = 0) the camera sees, by linear index, ascending.
std::vector<int> visibleCells(const GridSpec& grid, const Eigen::Isometry3d& camera_pose,
                              const Intrinsics& K);

// The voxels whose top-face centre lands in the image, ascending, ignoring occlusion.
std::vector<int> voxelsInView(const GridSpec& grid, const Eigen::Isometry3d& camera_pose,
                              const Intrinsics& K);

// The voxels the camera may see (the candidates of visibleVoxels()): every level of each
// column one of whose voxels (its box) reaches into the image, ascending. Looking straight
// down these are the columns of visibleCells() and one cell around them; a tilted camera sees
// the upper voxels of columns beyond its footprint's near edge. The pose model, the grid world
// and perception use this one set.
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
  // The depth sensor's own geometry (0: none, an ideal camera). A point nearer than
  // min_depth_m or farther than max_depth_m along the optical axis returns nothing; an active
  // stereo camera returns a point only where its second imager, stereo_baseline_m along the
  // optical +x axis, sees it too (the stereo shadow: a face turned away from it, or a point
  // that something hides from it).
  double min_depth_m = 0.0;
  double max_depth_m = 0.0;
  double stereo_baseline_m = 0.0;
  // Throws std::invalid_argument naming the field ("voxels.min_face_area_px: ...").
  void validate() const;
};

// The voxels of `candidates` that the camera sees: some face turned to the camera projects
// to at least min_face_area_px pixels and min_face_width_px across, and the rays to the
// centres of its four quadrants land in the image, min_border_px inside its border, at a
// depth the sensor returns, without passing through a voxel of `occluders` (linear indices;
// a voxel does not occlude itself); with a stereo baseline the face is turned to the second
// imager too and the rays from it pass no occluder either. An empty candidate that is seen is
// seen empty; an occupied one is a core cell. Ascending order is kept.
std::vector<int> visibleVoxels(const GridSpec& grid, const Eigen::Isometry3d& camera_pose,
                               const Intrinsics& K, const std::vector<int>& candidates,
                               const std::vector<int>& occluders,
                               const VisibilityOptions& options = {});

}  // namespace ape
