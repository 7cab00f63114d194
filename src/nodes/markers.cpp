#include "active_pose_estimation/nodes/markers.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <geometry_msgs/Point.h>
#include <std_msgs/ColorRGBA.h>

namespace ape_nodes {
namespace {

std_msgs::ColorRGBA colour(float r, float g, float b, float a) {
  std_msgs::ColorRGBA c;
  c.r = r;
  c.g = g;
  c.b = b;
  c.a = a;
  return c;
}

geometry_msgs::Point point(double x, double y, double z) {
  geometry_msgs::Point p;
  p.x = x;
  p.y = y;
  p.z = z;
  return p;
}

visualization_msgs::Marker baseMarker(const std_msgs::Header& header, const std::string& ns,
                                      int id, int type) {
  visualization_msgs::Marker m;
  m.header = header;
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.scale.x = m.scale.y = m.scale.z = 1.0;
  m.color = colour(1, 1, 1, 1);
  return m;
}

}  // namespace

std::array<float, 3> cellColour(ape::CellValue v) {
  switch (v) {
    case ape::CellValue::kEmpty: return {0.55f, 0.85f, 0.55f};
    case ape::CellValue::kCandidate: return {0.8f, 0.8f, 0.8f};
    case ape::CellValue::kObject: return {0.95f, 0.1f, 0.1f};
    case ape::CellValue::kOtherObject: return {0.2f, 0.3f, 0.95f};
    case ape::CellValue::kBlocked: return {0.15f, 0.15f, 0.15f};
  }
  return {1.f, 1.f, 1.f};
}

visualization_msgs::Marker mapMarker(const ape::Grid2D& map, const ape::GridSpec& grid,
                                     const std_msgs::Header& header, const std::string& ns,
                                     int id) {
  auto m = baseMarker(header, ns, id, visualization_msgs::Marker::CUBE_LIST);
  const double c = grid.cell_size_m;
  m.scale.x = m.scale.y = 0.92 * c;
  m.scale.z = 0.001;
  for (int i = 0; i < map.size() && i < grid.numCells(); ++i) {
    if (map[i] == ape::CellValue::kCandidate) continue;
    const ape::Cell2 cell = grid.cell2(i);
    const auto rgb = cellColour(map[i]);
    const Eigen::Vector3d centre = grid.cellCentre(cell);
    m.points.push_back(point(centre.x(), centre.y(), 0.0005));
    m.colors.push_back(colour(rgb[0], rgb[1], rgb[2], 0.6f));
  }
  return m;
}

namespace {

// Belief weights relative to the largest: the colour ramp and the height run from 0 to that
// largest weight, whatever its value (a wide early belief and a sharp late one both show their
// shape); weights below 1 % of it are left out.
double largest(const std::vector<double>& weights) {
  double top = 0.0;
  for (double w : weights)
    if (std::isfinite(w)) top = std::max(top, w);
  return top;
}

std_msgs::ColorRGBA rampColour(double relative, float alpha_min, float alpha_span) {
  const float s = static_cast<float>(std::clamp(relative, 0.0, 1.0));
  return colour(0.3f + 0.7f * s, 0.1f, 1.0f - 0.3f * s, alpha_min + alpha_span * s);
}

std::string percent(double share) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f %%", 100.0 * share);
  return buf;
}

}  // namespace

std::vector<visualization_msgs::Marker> densityMarkers(const std::vector<double>& cell_weight,
                                                       const ape::GridSpec& grid,
                                                       const std_msgs::Header& header, int id) {
  auto m = baseMarker(header, "belief_per_cell", id, visualization_msgs::Marker::CUBE_LIST);
  const double c = grid.cell_size_m;
  m.scale.x = m.scale.y = 0.6 * c;
  m.scale.z = 0.004;
  const double top = largest(cell_weight);
  for (int i = 0; i < static_cast<int>(cell_weight.size()) && i < grid.numCells(); ++i) {
    const double r = top > 0.0 ? cell_weight[i] / top : 0.0;
    if (!(r >= 0.01)) continue;
    const ape::Cell2 cell = grid.cell2(i);
    const Eigen::Vector3d centre = grid.cellCentre(cell);
    m.points.push_back(point(centre.x(), centre.y(), 0.004 + 0.04 * r));
    m.colors.push_back(rampColour(r, 0.5f, 0.5f));
  }
  return {m, legendMarker(grid, header, "belief_per_cell_scale", id + 100, 0,
                          "cells: magenta = " + percent(top) +
                              " of the particles, blue = 1 % of that")};
}

std::vector<visualization_msgs::Marker> voxelDensityMarkers(const std::vector<double>& voxel_weight,
                                                            const ape::GridSpec& grid,
                                                            const std_msgs::Header& header,
                                                            int id) {
  auto m = baseMarker(header, "belief_per_voxel", id, visualization_msgs::Marker::CUBE_LIST);
  const double c = grid.cell_size_m;
  m.scale.x = m.scale.y = m.scale.z = 0.7 * c;
  const double top = largest(voxel_weight);
  for (int i = 0; i < static_cast<int>(voxel_weight.size()) && i < grid.numVoxels(); ++i) {
    const double r = top > 0.0 ? voxel_weight[i] / top : 0.0;
    if (!(r >= 0.01)) continue;
    const Eigen::Vector3d p = grid.voxelCentre(grid.cell3(i));
    m.points.push_back(point(p.x(), p.y(), p.z()));
    m.colors.push_back(rampColour(r, 0.15f, 0.75f));
  }
  return {m, legendMarker(grid, header, "belief_per_voxel_scale", id + 100, 1,
                          "voxels: magenta = " + percent(top) +
                              " of the particles, faint blue = 1 % of that")};
}

visualization_msgs::Marker legendMarker(const ape::GridSpec& grid, const std_msgs::Header& header,
                                        const std::string& ns, int id, int line,
                                        const std::string& text) {
  auto m = baseMarker(header, ns, id, visualization_msgs::Marker::TEXT_VIEW_FACING);
  const double c = grid.cell_size_m;
  // Beside the grid's far edge (+y), one line per row, left-aligned in effect by its centre.
  m.pose.position.x = 0.5 * grid.width * c;
  m.pose.position.y = (grid.height + 1.5 + 1.5 * line) * c;
  m.pose.position.z = 0.01;
  m.pose.orientation.w = 1.0;
  m.scale.z = 0.9 * c;  // text height
  m.color = colour(1.0f, 1.0f, 1.0f, 1.0f);
  m.text = text;
  return m;
}

visualization_msgs::MarkerArray deleteAllMarkers() {
  visualization_msgs::MarkerArray a;
  visualization_msgs::Marker m;
  m.action = visualization_msgs::Marker::DELETEALL;
  a.markers.push_back(m);
  return a;
}

visualization_msgs::Marker footprintMarker(const std::vector<int>& footprint_cells,
                                           const ape::GridSpec& grid,
                                           const std_msgs::Header& header, int id) {
  auto m = baseMarker(header, "camera_footprint", id, visualization_msgs::Marker::LINE_LIST);
  m.scale.x = 0.004;  // line width, m
  m.color = colour(1.0f, 0.85f, 0.0f, 1.0f);
  if (footprint_cells.empty()) return m;
  int x0 = grid.width, y0 = grid.height, x1 = -1, y1 = -1;
  for (int i : footprint_cells) {
    const ape::Cell2 cell = grid.cell2(i);
    x0 = std::min(x0, cell.x);
    y0 = std::min(y0, cell.y);
    x1 = std::max(x1, cell.x + 1);
    y1 = std::max(y1, cell.y + 1);
  }
  const double c = grid.cell_size_m, z = 0.006;
  // The outline of every footprint cell's edges that border a cell outside the footprint.
  std::vector<bool> in(grid.numCells(), false);
  for (int i : footprint_cells)
    if (i >= 0 && i < grid.numCells()) in[i] = true;
  auto inside = [&](int x, int y) {
    return x >= 0 && y >= 0 && x < grid.width && y < grid.height && in[grid.index(ape::Cell2{x, y})];
  };
  auto edge = [&](double ax, double ay, double bx, double by) {
    m.points.push_back(point(ax * c, ay * c, z));
    m.points.push_back(point(bx * c, by * c, z));
  };
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      if (!inside(x, y)) continue;
      if (!inside(x, y - 1)) edge(x, y, x + 1, y);
      if (!inside(x, y + 1)) edge(x, y + 1, x + 1, y + 1);
      if (!inside(x - 1, y)) edge(x, y, x, y + 1);
      if (!inside(x + 1, y)) edge(x + 1, y, x + 1, y + 1);
    }
  return m;
}

visualization_msgs::Marker voxelWireMarker(const std::vector<ape::Cell3>& voxels,
                                           const ape::GridSpec& grid,
                                           const std_msgs::Header& header, const std::string& ns,
                                           int id, const std::array<float, 4>& rgba) {
  auto m = baseMarker(header, ns, id, visualization_msgs::Marker::LINE_LIST);
  m.scale.x = 0.0025;  // line width, m
  m.color = colour(rgba[0], rgba[1], rgba[2], rgba[3]);
  const double h = 0.53 * grid.cell_size_m;  // a little outside the cube: the truth shows inside
  for (const ape::Cell3& v : voxels) {
    const Eigen::Vector3d p = grid.voxelCentre(v);
    // The 12 edges: for each axis, the 4 edges along it.
    for (int axis = 0; axis < 3; ++axis)
      for (int corner = 0; corner < 4; ++corner) {
        Eigen::Vector3d a = p, b = p;
        const int u = (axis + 1) % 3, w = (axis + 2) % 3;
        a[u] = b[u] = p[u] + ((corner & 1) ? h : -h);
        a[w] = b[w] = p[w] + ((corner & 2) ? h : -h);
        a[axis] = p[axis] - h;
        b[axis] = p[axis] + h;
        m.points.push_back(point(a.x(), a.y(), a.z()));
        m.points.push_back(point(b.x(), b.y(), b.z()));
      }
  }
  return m;
}

visualization_msgs::Marker voxelMarker(const std::vector<ape::Cell3>& voxels,
                                       const ape::GridSpec& grid, const std_msgs::Header& header,
                                       const std::string& ns, int id,
                                       const std::array<float, 4>& rgba) {
  auto m = baseMarker(header, ns, id, visualization_msgs::Marker::CUBE_LIST);
  const double c = grid.cell_size_m;
  m.scale.x = m.scale.y = m.scale.z = 1.02 * c;
  m.color = colour(rgba[0], rgba[1], rgba[2], rgba[3]);
  for (const ape::Cell3& v : voxels) {
    const Eigen::Vector3d p = grid.voxelCentre(v);
    m.points.push_back(point(p.x(), p.y(), p.z()));
  }
  return m;
}

}  // namespace ape_nodes
