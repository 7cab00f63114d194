// The estimators' rviz markers: the map of cell values, the belief per cell and per voxel
// (relative, with a legend line of their scale), the camera footprint, voxel sets solid or as a
// wire frame (an estimate drawn over the truth), and the DELETEALL that clears a publisher's
// old markers (a new episode). sim_node's world markers are in conversions.h.
//
// Frame: `table` (origin at the outer corner of cell (0, 0), x and y along the grid, z up).
// Units: metres; colours in [0, 1].
#pragma once

#include <array>
#include <string>
#include <vector>

#include <std_msgs/Header.h>
#include <visualization_msgs/MarkerArray.h>

#include "active_pose_estimation/core/cell_value.h"
#include "active_pose_estimation/core/grid.h"

namespace ape_nodes {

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

}  // namespace ape_nodes
