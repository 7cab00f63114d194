// Writes the seed inputs of the message targets (belief, image, cloud) into <dir>/<target>/:
// serialised messages as the nodes receive them, made from the shipped configuration and
// object library, with the view header of fuzz_view.h first for image and cloud. The YAML
// targets' seeds are files: test/fuzz/corpus/ and the shipped config/ (scripts/test_sanitizers.sh).
//
//   fuzz_seeds <dir>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/image_encodings.h>

#include <sys/stat.h>

#include <cstring>
#include <fstream>
#include <iostream>

#include "active_pose_estimation/BeliefArray.h"
#include "active_pose_estimation/core/scene.h"
#include "active_pose_estimation/nodes/belief_message.h"
#include "fuzz_common.h"
#include "fuzz_view.h"

namespace {

std::string g_dir;

template <class M>
void write(const std::string& target, const std::string& name, const M& msg,
           const uint8_t* header = nullptr) {
  const uint32_t n = ros::serialization::serializationLength(msg);
  std::vector<uint8_t> bytes(n);
  ros::serialization::OStream stream(bytes.data(), n);
  ros::serialization::serialize(stream, msg);
  const std::string dir = g_dir + "/" + target;
  ::mkdir(dir.c_str(), 0755);
  std::ofstream out(dir + "/" + name, std::ios::binary);
  if (header) out.write(reinterpret_cast<const char*>(header), ape_fuzz::kViewHeaderBytes);
  out.write(reinterpret_cast<const char*>(bytes.data()), n);
  if (!out) throw std::runtime_error("cannot write " + dir + "/" + name);
}

void beliefSeeds() {
  const ape::ObjectLibrary& lib = ape_fuzz::library();
  const ape::GridSpec grid = ape_fuzz::configuration().shared.grid;
  for (const char* object : {"L", "T", "I"}) {
    ape::BeliefHandOff h;
    h.object = object;
    h.grid = grid;
    h.map = ape::Grid2D(grid.width, grid.height, ape::CellValue::kCandidate);
    h.map.at(ape::Cell2{0, 0}) = ape::CellValue::kEmpty;
    h.map.at(ape::Cell2{7, 7}) = ape::CellValue::kObject;
    h.agent = ape::Cell2{7, 6};
    const auto poses = ape::enumeratePlacements(lib.get(object), ape::PlacementSet::kFlat, grid,
                                                std::vector<ape::Cell2>{});
    for (size_t i = 0; i < poses.size() && h.particles.size() < 12; i += 37)
      h.particles.push_back({1.0, poses[i]});
    write("belief", std::string("handoff_") + object, ape_nodes::toBeliefArray(h, {}));
  }
}

// What the straight-down camera over `cell` sees of a table with a red block (the target)
// and a blue one on cells near it, one level high: per pixel the optical-frame point.
struct Scene {
  ape::GridSpec grid;
  ape::Cell2 cell{7, 7};
  double height_m = 0.20;
  int label(int cx, int cy) const {  // 0 table, 1 target, 2 other
    if ((cx == 7 || cx == 8) && cy == 7) return 1;
    if (cx == 6 && cy == 8) return 2;
    return 0;
  }
};

void view(const Scene& s, const ape::Intrinsics& K, int u, int v, Eigen::Vector3f* p,
          uint32_t* rgb) {
  const double c = s.grid.cell_size_m;
  const Eigen::Vector3d ray((u + 0.5 - K.cx) / K.fx, (v + 0.5 - K.cy) / K.fy, 1.0);
  ape::CameraSpec down;
  down.height_m = s.height_m;
  const Eigen::Isometry3d T = ape::cameraPoseOverCell(s.grid, s.cell, down);
  for (double depth : {s.height_m - c, s.height_m}) {  // the block tops, then the table
    const Eigen::Vector3d q = T * (depth * ray);
    const int l = s.label(static_cast<int>(std::floor(q.x() / c)),
                          static_cast<int>(std::floor(q.y() / c)));
    if (depth < s.height_m && l == 0) continue;
    *p = (depth * ray).cast<float>();
    *rgb = l == 1 ? 0xD01010u : l == 2 ? 0x1030D0u : 0xE0E0E0u;
    return;
  }
}

void imageSeeds() {
  const Scene s;
  for (int variant = 0; variant < 3; ++variant) {
    const int w = variant == 2 ? 8 : 16, h = variant == 2 ? 6 : 12;
    const ape::Intrinsics K = ape::Intrinsics::fromFieldOfView(w, h, 28.0 * M_PI / 180.0);
    sensor_msgs::Image img;
    img.width = w;
    img.height = h;
    img.encoding = variant == 1 ? sensor_msgs::image_encodings::BGR8
                                : sensor_msgs::image_encodings::RGB8;
    img.step = 3 * w + (variant == 1 ? 2 : 0);  // a padded row too
    img.data.assign(static_cast<size_t>(img.step) * h, 0);
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u) {
        Eigen::Vector3f p;
        uint32_t rgb = 0;
        view(s, K, u, v, &p, &rgb);
        uint8_t* px = &img.data[v * img.step + 3 * u];
        const uint8_t r = rgb >> 16, g = (rgb >> 8) & 0xff, b = rgb & 0xff;
        px[0] = variant == 1 ? b : r;
        px[1] = g;
        px[2] = variant == 1 ? r : b;
      }
    uint8_t header[ape_fuzz::kViewHeaderBytes];
    ape_fuzz::encodeView(w, h, 28, s.cell, s.height_m, variant == 2, header);
    write("image", "image_" + std::to_string(variant), img, header);
  }
}

void cloudSeeds() {
  const Scene s;
  for (int variant = 0; variant < 3; ++variant) {
    const int w = 12, h = 12;
    const ape::Intrinsics K = ape::Intrinsics::fromFieldOfView(w, h, 28.0 * M_PI / 180.0);
    sensor_msgs::PointCloud2 cloud;
    const bool organised = variant != 2;
    cloud.width = organised ? w : w * h;
    cloud.height = organised ? h : 1;
    const char* names[] = {"x", "y", "z", "rgb"};
    for (int f = 0; f < 4; ++f) {
      sensor_msgs::PointField field;
      field.name = names[f];
      field.offset = 4 * f;
      field.datatype = f == 3 && variant == 1 ? sensor_msgs::PointField::UINT32
                                              : sensor_msgs::PointField::FLOAT32;
      field.count = 1;
      cloud.fields.push_back(field);
    }
    cloud.point_step = 16;
    cloud.row_step = cloud.point_step * cloud.width;
    cloud.is_dense = false;
    cloud.data.assign(static_cast<size_t>(cloud.row_step) * cloud.height, 0);
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u) {
        Eigen::Vector3f p;
        uint32_t rgb = 0;
        view(s, K, u, v, &p, &rgb);
        if (variant == 0 && u == 0 && v == 0) p.setConstant(std::nanf(""));  // no return
        uint8_t* dst = &cloud.data[(static_cast<size_t>(v) * w + u) * 16];
        std::memcpy(dst, p.data(), 12);
        std::memcpy(dst + 12, &rgb, 4);
      }
    uint8_t header[ape_fuzz::kViewHeaderBytes];
    ape_fuzz::encodeView(w, h, 28, s.cell, s.height_m, false, header);
    write("cloud", "cloud_" + std::to_string(variant), cloud, header);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: fuzz_seeds <dir>\n";
    return 2;
  }
  g_dir = argv[1];
  ::mkdir(g_dir.c_str(), 0755);
  try {
    beliefSeeds();
    imageSeeds();
    cloudSeeds();
  } catch (const std::exception& e) {
    std::cerr << "fuzz_seeds: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
