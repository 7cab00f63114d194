// Conversions of the search/pose pipeline (free functions, no node state): the belief
// hand-off <-> BeliefArray, sensor messages -> the ROS-free perception views, and the rviz
// markers of the two estimator nodes.
//
// Frames: BeliefArray, markers and estimates are in the `table` frame (origin at the outer
// corner of cell (0, 0), x and y along the grid, z up); images and clouds in the camera's
// REP 103 optical frame. Units: metres, pixels; weights are normalised shares.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include <geometry_msgs/Pose.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Header.h>
#include <visualization_msgs/MarkerArray.h>

#include "active_pose_estimation/BeliefArray.h"
#include "active_pose_estimation/GroundTruth.h"
#include "active_pose_estimation/ObjectCells.h"
#include "active_pose_estimation/core/camera.h"
#include "active_pose_estimation/core/object_library.h"
#include "active_pose_estimation/pose/hand_off.h"

namespace ape_nodes {

// ------------------------------------------------------------------ belief hand-off

/// The hand-off as a message: header as given (frame `table`), the map as uint8 CellValue
/// (index x + grid_width * y), the agent cell, one Particle per hand-off particle.
active_pose_estimation::BeliefArray toBeliefArray(const ape::BeliefHandOff& handoff,
                                                  const std_msgs::Header& header);

/// The message as a hand-off, exactly inverting toBeliefArray. Throws std::invalid_argument
/// with a message naming the field for a malformed message: empty object, zero or
/// non-positive grid size, non-finite or non-positive cell size, map size != width * height,
/// a map value > 4, agent off the grid, zero particles, an orientation > 7, a weight that is
/// NaN, infinite or negative, or weights summing to zero.
ape::BeliefHandOff fromBeliefArray(const active_pose_estimation::BeliefArray& msg);

// ------------------------------------------------------------------ sensor messages

/// The largest image side accepted from a CameraInfo or an image (a guard against sizes that
/// overflow int or allocate gigabytes, not a limit of the models).
constexpr uint32_t kMaxImageSidePx = 16384;

/// The intrinsics (pixel-corner convention of core/camera.h) of a ROS CameraInfo (pixel
/// centres): cx, cy get +0.5, undoing toCameraInfo. Throws std::invalid_argument naming the
/// field for a zero or too large size (kMaxImageSidePx), a K with NaN or infinities,
/// non-positive focal lengths, or a principal point outside the image.
ape::Intrinsics intrinsicsFromCameraInfo(const sensor_msgs::CameraInfo& info);

/// Whether the CameraInfo names any non-zero distortion coefficient: the models assume a
/// rectified image (README "Using it on a robot").
bool hasDistortion(const sensor_msgs::CameraInfo& info);

/// The image as tightly packed rgb8 bytes (width * height * 3), from rgb8 or bgr8 with any
/// row step. Throws std::invalid_argument naming the encoding or the size problem.
std::vector<uint8_t> packedRgb(const sensor_msgs::Image& image);

/// A PointCloud2 with FLOAT32 x, y, z and a packed rgb (FLOAT32 or UINT32 bits 0x00RRGGBB)
/// as arrays for the perception views; NaN points are kept. Throws std::invalid_argument
/// when a field is missing or the data is shorter than width * height * point_step.
struct CloudArrays {
  std::vector<Eigen::Vector3f> points;  ///< optical frame, metres
  std::vector<uint32_t> rgb;            ///< 0x00RRGGBB
};
CloudArrays cloudArrays(const sensor_msgs::PointCloud2& cloud);

/// The camera's grid cell under a camera pose (table frame): the cell containing the optical
/// centre's (x, y); false when off the grid.
bool cameraCell(const ape::GridSpec& grid, const Eigen::Isometry3d& table_T_camera,
                ape::Cell2* cell);

// ------------------------------------------------------------------ estimates and markers

/// An estimated pose and its voxels in a GroundTruth message (same fields as sim's truth).
active_pose_estimation::GroundTruth toEstimateCells(const ape::PlacedObject& estimate,
                                                    const std::vector<ape::Cell3>& voxels,
                                                    const Eigen::Isometry3d& pose,
                                                    const std_msgs::Header& header);

/// The colour (r, g, b in [0, 1]) rviz shows for a cell value.
std::array<float, 3> cellColour(ape::CellValue v);

/// A flat CUBE_LIST of the map's cells at z = 0.5 mm, coloured by value (candidate cells
/// are left out so the table shows through), namespace `ns`, id `id`.
visualization_msgs::Marker mapMarker(const ape::Grid2D& map, const ape::GridSpec& grid,
                                     const std_msgs::Header& header, const std::string& ns,
                                     int id);

/// Particle density per cell: a CUBE_LIST of columns over the cells with summed particle
/// weight >= 0.5 %, height (up to 2 cells) and colour (blue -> magenta) by the weight.
/// The belief per cell (`cell_weight` per linear cell index: the weight of the particles whose
/// footprint covers the cell), coloured and raised relative to the largest weight (its value
/// is in the second marker, a legend line); cells below 1 % of it are left out.
std::vector<visualization_msgs::Marker> densityMarkers(const std::vector<double>& cell_weight,
                                                       const ape::GridSpec& grid,
                                                       const std_msgs::Header& header, int id);
/// The same per voxel (cubes, more opaque for more belief).
std::vector<visualization_msgs::Marker> voxelDensityMarkers(const std::vector<double>& voxel_weight,
                                                            const ape::GridSpec& grid,
                                                            const std_msgs::Header& header,
                                                            int id);
/// A line of legend text beside the grid's +y edge; `line` counts the rows outward.
visualization_msgs::Marker legendMarker(const ape::GridSpec& grid, const std_msgs::Header& header,
                                        const std::string& ns, int id, int line,
                                        const std::string& text);
/// One DELETEALL marker: clears a publisher's old markers (a new episode).
visualization_msgs::MarkerArray deleteAllMarkers();
/// The 12 edges of each voxel's cube, drawn a little outside it (an estimate over the truth).
visualization_msgs::Marker voxelWireMarker(const std::vector<ape::Cell3>& voxels,
                                           const ape::GridSpec& grid,
                                           const std_msgs::Header& header, const std::string& ns,
                                           int id, const std::array<float, 4>& rgba);

/// A hash of a view's data that tells a re-published copy (the same bytes) from a new view;
/// never 0.
uint64_t viewHash(const std::vector<uint8_t>& data);

/// The camera footprint: a LINE_STRIP around the cells the camera sees from `agent` (table
/// level), plus the agent cell itself as a yellow frame.
visualization_msgs::Marker footprintMarker(const std::vector<int>& footprint_cells,
                                           const ape::GridSpec& grid,
                                           const std_msgs::Header& header, int id);

/// A CUBE_LIST of voxels (cube size = cell size), one colour and alpha.
visualization_msgs::Marker voxelMarker(const std::vector<ape::Cell3>& voxels,
                                       const ape::GridSpec& grid, const std_msgs::Header& header,
                                       const std::string& ns, int id,
                                       const std::array<float, 4>& rgba);

/// A discrete pose and its voxels as ObjectCells (the action results' estimate).
active_pose_estimation::ObjectCells toObjectCells(const ape::PlacedObject& pose,
                                                  const std::vector<ape::Cell3>& voxels);

/// An Eigen pose as a geometry_msgs pose.
geometry_msgs::Pose toPoseMsg(const Eigen::Isometry3d& pose);

}  // namespace ape_nodes
