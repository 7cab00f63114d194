#include "active_pose_estimation/nodes/belief_conversions.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <geometry_msgs/Point.h>
#include <sensor_msgs/image_encodings.h>
#include <std_msgs/ColorRGBA.h>

namespace ape_nodes {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("BeliefArray: " + what);
}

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

// ------------------------------------------------------------------ belief hand-off

active_pose_estimation::BeliefArray toBeliefArray(const ape::BeliefHandOff& h,
                                                  const std_msgs::Header& header) {
  active_pose_estimation::BeliefArray msg;
  msg.header = header;
  msg.object = h.object;
  msg.grid_width = static_cast<uint32_t>(h.grid.width);
  msg.grid_height = static_cast<uint32_t>(h.grid.height);
  msg.grid_levels = static_cast<uint32_t>(h.grid.levels);
  msg.cell_size_m = h.grid.cell_size_m;
  msg.map.resize(h.map.size());
  for (int i = 0; i < h.map.size(); ++i) msg.map[i] = static_cast<uint8_t>(h.map[i]);
  msg.agent_x = h.agent.x;
  msg.agent_y = h.agent.y;
  msg.particles.reserve(h.particles.size());
  for (const ape::HandOffParticle& p : h.particles) {
    active_pose_estimation::Particle q;
    q.weight = p.weight;
    q.anchor_x = p.pose.anchor.x;
    q.anchor_y = p.pose.anchor.y;
    q.orientation = static_cast<uint8_t>(p.pose.orientation);
    msg.particles.push_back(q);
  }
  return msg;
}

ape::BeliefHandOff fromBeliefArray(const active_pose_estimation::BeliefArray& msg) {
  require(!msg.object.empty(), "object is empty");
  require(msg.grid_width > 0 && msg.grid_height > 0 && msg.grid_levels > 0,
          "grid_width, grid_height and grid_levels must be > 0");
  require(msg.grid_width <= 1000 && msg.grid_height <= 1000 && msg.grid_levels <= 1000,
          "grid size above 1000 cells");
  require(std::isfinite(msg.cell_size_m) && msg.cell_size_m > 0.0,
          "cell_size_m must be finite and > 0");
  const size_t cells = static_cast<size_t>(msg.grid_width) * msg.grid_height;
  require(msg.map.size() == cells, "map has " + std::to_string(msg.map.size()) +
                                       " values, grid_width * grid_height is " +
                                       std::to_string(cells));
  require(!msg.particles.empty(), "no particles");

  ape::BeliefHandOff h;
  h.object = msg.object;
  h.grid.width = static_cast<int>(msg.grid_width);
  h.grid.height = static_cast<int>(msg.grid_height);
  h.grid.levels = static_cast<int>(msg.grid_levels);
  h.grid.cell_size_m = msg.cell_size_m;
  h.map = ape::Grid2D(h.grid.width, h.grid.height);
  for (size_t i = 0; i < cells; ++i) {
    require(msg.map[i] < ape::kNumCellValues,
            "map[" + std::to_string(i) + "] = " + std::to_string(msg.map[i]) +
                " is not a cell value (0..4)");
    h.map[static_cast<int>(i)] = static_cast<ape::CellValue>(msg.map[i]);
  }
  h.agent = ape::Cell2{msg.agent_x, msg.agent_y};
  require(h.grid.contains(h.agent), "agent cell (" + std::to_string(msg.agent_x) + ", " +
                                        std::to_string(msg.agent_y) + ") is off the grid");
  double sum = 0.0;
  h.particles.reserve(msg.particles.size());
  for (size_t i = 0; i < msg.particles.size(); ++i) {
    const auto& q = msg.particles[i];
    const std::string name = "particles[" + std::to_string(i) + "]";
    require(q.orientation < ape::Shape::kNumOrientations,
            name + ".orientation = " + std::to_string(q.orientation) + " is not 0..7");
    require(std::isfinite(q.weight) && q.weight >= 0.0,
            name + ".weight must be finite and >= 0");
    ape::HandOffParticle p;
    p.weight = q.weight;
    p.pose.object = msg.object;
    p.pose.orientation = q.orientation;
    p.pose.anchor = ape::Cell2{q.anchor_x, q.anchor_y};
    sum += q.weight;
    h.particles.push_back(p);
  }
  require(sum > 0.0, "the particle weights sum to 0");
  return h;
}

// ------------------------------------------------------------------ sensor messages

ape::Intrinsics intrinsicsFromCameraInfo(const sensor_msgs::CameraInfo& info) {
  auto fail = [](const std::string& why) { throw std::invalid_argument("CameraInfo: " + why); };
  if (info.width == 0 || info.height == 0) fail("width and height must be > 0");
  if (info.width > kMaxImageSidePx || info.height > kMaxImageSidePx)
    fail("width and height must be at most " + std::to_string(kMaxImageSidePx) + " px (" +
         std::to_string(info.width) + " x " + std::to_string(info.height) + ")");
  for (size_t i = 0; i < info.K.size(); ++i)
    if (!std::isfinite(info.K[i])) fail("K[" + std::to_string(i) + "] is not finite");
  if (!(info.K[0] > 0.0) || !(info.K[4] > 0.0)) fail("K[0] (fx) and K[4] (fy) must be > 0");
  // A principal point outside the image is a broken calibration (or a swapped K).
  if (!(info.K[2] >= -0.5 && info.K[2] <= info.width - 0.5))
    fail("K[2] (cx = " + std::to_string(info.K[2]) + ") must lie within the image");
  if (!(info.K[5] >= -0.5 && info.K[5] <= info.height - 0.5))
    fail("K[5] (cy = " + std::to_string(info.K[5]) + ") must lie within the image");
  ape::Intrinsics K;
  K.width = static_cast<int>(info.width);
  K.height = static_cast<int>(info.height);
  K.fx = info.K[0];
  K.fy = info.K[4];
  K.cx = info.K[2] + 0.5;  // pixel centres (ROS) -> pixel corners (core/camera.h)
  K.cy = info.K[5] + 0.5;
  K.validate();
  return K;
}

bool hasDistortion(const sensor_msgs::CameraInfo& info) {
  for (double d : info.D)
    if (d != 0.0) return true;
  return false;
}

std::vector<uint8_t> packedRgb(const sensor_msgs::Image& image) {
  namespace enc = sensor_msgs::image_encodings;
  const bool rgb = image.encoding == enc::RGB8, bgr = image.encoding == enc::BGR8;
  if (!rgb && !bgr)
    throw std::invalid_argument("image encoding '" + image.encoding +
                                "' is not supported (rgb8 or bgr8)");
  const size_t w = image.width, h = image.height;
  if (w == 0 || h == 0) throw std::invalid_argument("image is empty");
  if (w > kMaxImageSidePx || h > kMaxImageSidePx)
    throw std::invalid_argument("image of " + std::to_string(w) + " x " + std::to_string(h) +
                                " px is larger than " + std::to_string(kMaxImageSidePx) + " px");

  if (image.step < 3 * w || image.data.size() < image.step * h)
    throw std::invalid_argument("image data (" + std::to_string(image.data.size()) +
                                " bytes, step " + std::to_string(image.step) +
                                ") too short for " + std::to_string(w) + " x " +
                                std::to_string(h) + " px");
  std::vector<uint8_t> out(w * h * 3);
  for (size_t v = 0; v < h; ++v) {
    const uint8_t* row = image.data.data() + v * image.step;
    uint8_t* dst = out.data() + v * w * 3;
    if (rgb) {
      std::memcpy(dst, row, w * 3);
    } else {
      for (size_t u = 0; u < w; ++u) {
        dst[3 * u] = row[3 * u + 2];
        dst[3 * u + 1] = row[3 * u + 1];
        dst[3 * u + 2] = row[3 * u];
      }
    }
  }
  return out;
}

CloudArrays cloudArrays(const sensor_msgs::PointCloud2& cloud) {
  int ox = -1, oy = -1, oz = -1, orgb = -1;
  for (const auto& f : cloud.fields) {
    const bool f32 = f.datatype == sensor_msgs::PointField::FLOAT32 && f.count == 1;
    if (f.name == "x" && f32) ox = static_cast<int>(f.offset);
    if (f.name == "y" && f32) oy = static_cast<int>(f.offset);
    if (f.name == "z" && f32) oz = static_cast<int>(f.offset);
    if ((f.name == "rgb" || f.name == "rgba") &&
        (f32 || f.datatype == sensor_msgs::PointField::UINT32))
      orgb = static_cast<int>(f.offset);
  }
  if (ox < 0 || oy < 0 || oz < 0 || orgb < 0)
    throw std::invalid_argument("PointCloud2 needs FLOAT32 fields x, y, z and a packed rgb");
  if (cloud.is_bigendian)
    throw std::invalid_argument("PointCloud2: big-endian data is not supported");
  const size_t n = static_cast<size_t>(cloud.width) * cloud.height;
  const size_t step = cloud.point_step;
  const size_t max_offset = static_cast<size_t>(std::max({ox, oy, oz, orgb})) + 4;
  if (step < max_offset || cloud.row_step < step * cloud.width ||
      cloud.data.size() < static_cast<size_t>(cloud.row_step) * cloud.height)
    throw std::invalid_argument("PointCloud2: data shorter than its width, height and steps");
  CloudArrays out;
  out.points.resize(n);
  out.rgb.resize(n);
  size_t k = 0;
  for (size_t r = 0; r < cloud.height; ++r) {
    const uint8_t* row = cloud.data.data() + r * cloud.row_step;
    for (size_t c = 0; c < cloud.width; ++c, ++k) {
      const uint8_t* p = row + c * step;
      float x, y, z;
      std::memcpy(&x, p + ox, 4);
      std::memcpy(&y, p + oy, 4);
      std::memcpy(&z, p + oz, 4);
      out.points[k] = Eigen::Vector3f(x, y, z);
      uint32_t rgb;
      std::memcpy(&rgb, p + orgb, 4);
      out.rgb[k] = rgb & 0x00FFFFFFu;
    }
  }
  return out;
}

bool cameraCell(const ape::GridSpec& grid, const Eigen::Isometry3d& table_T_camera,
                ape::Cell2* cell) {
  const Eigen::Vector3d t = table_T_camera.translation();
  if (!t.allFinite()) return false;
  const ape::Cell2 c{static_cast<int>(std::floor(t.x() / grid.cell_size_m)),
                     static_cast<int>(std::floor(t.y() / grid.cell_size_m))};
  if (!grid.contains(c)) return false;
  *cell = c;
  return true;
}

// ------------------------------------------------------------------ estimates and markers

geometry_msgs::Pose toPoseMsg(const Eigen::Isometry3d& pose) {
  geometry_msgs::Pose p;
  p.position.x = pose.translation().x();
  p.position.y = pose.translation().y();
  p.position.z = pose.translation().z();
  const Eigen::Quaterniond q(pose.rotation());
  p.orientation.x = q.x();
  p.orientation.y = q.y();
  p.orientation.z = q.z();
  p.orientation.w = q.w();
  return p;
}

active_pose_estimation::GroundTruth toEstimateCells(const ape::PlacedObject& estimate,
                                                    const std::vector<ape::Cell3>& voxels,
                                                    const Eigen::Isometry3d& pose,
                                                    const std_msgs::Header& header) {
  active_pose_estimation::GroundTruth m;
  m.header = header;
  m.object = estimate.object;
  m.anchor_x = estimate.anchor.x;
  m.anchor_y = estimate.anchor.y;
  m.orientation = static_cast<uint8_t>(estimate.orientation);
  m.pose = toPoseMsg(pose);
  for (const ape::Cell3& v : voxels) {
    m.voxel_x.push_back(v.x);
    m.voxel_y.push_back(v.y);
    m.voxel_z.push_back(v.z);
  }
  return m;
}

active_pose_estimation::ObjectCells toObjectCells(const ape::PlacedObject& pose,
                                                  const std::vector<ape::Cell3>& voxels) {
  active_pose_estimation::ObjectCells m;
  m.object = pose.object;
  m.anchor_x = pose.anchor.x;
  m.anchor_y = pose.anchor.y;
  m.orientation = static_cast<uint8_t>(pose.orientation);
  for (const ape::Cell3& v : voxels) {
    m.voxel_x.push_back(v.x);
    m.voxel_y.push_back(v.y);
    m.voxel_z.push_back(v.z);
  }
  return m;
}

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
    m.points.push_back(point((cell.x + 0.5) * c, (cell.y + 0.5) * c, 0.0005));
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
    m.points.push_back(point((cell.x + 0.5) * c, (cell.y + 0.5) * c, 0.004 + 0.04 * r));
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

uint64_t viewHash(const std::vector<uint8_t>& data) {
  // FNV-1a over the size and at most 64 Ki bytes spread over the data: enough to tell a
  // re-published copy (identical bytes) from a new view, cheap for a 10 MB cloud.
  uint64_t h = 1469598103934665603ull;
  auto mix = [&h](uint64_t b) {
    h ^= b;
    h *= 1099511628211ull;
  };
  const size_t n = data.size();
  for (int k = 0; k < 8; ++k) mix((n >> (8 * k)) & 0xff);
  const size_t stride = std::max<size_t>(1, n / 65536);
  for (size_t i = 0; i < n; i += stride) mix(data[i]);
  return h == 0 ? 1 : h;  // 0 means "no view"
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
