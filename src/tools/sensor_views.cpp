// ape_sensor_views: one view of a scene rendered under each sensor profile, colour above
// depth, as one PNG (doc/sensor_profiles.png). The geometry is the same for every profile;
// only the profile's noise, range limits and light differ.
//
//   ape_sensor_views --out doc/sensor_profiles.png     (the defaults: the figure of doc/)
//   ape_sensor_views --scene upright_t --cell 11,12 --size 128 --out t.png ideal d405
//
// Depth is drawn grey from near (white) to far (dark) over the range of the ideal frame;
// pixels without a return are magenta.
#include <CLI/CLI.hpp>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include "active_pose_estimation/core/object_library.h"
#include "active_pose_estimation/core/scene.h"
#include "active_pose_estimation/core/yaml_util.h"
#include "active_pose_estimation/sim/scene_world.h"
#include "active_pose_estimation/sim/sensor_profile.h"
#include "active_pose_estimation/sim/simulator.h"
#include "package_files.h"

namespace {

cv::Mat colourImage(const ape::sim::RgbdFrame& f) {
  cv::Mat rgb(f.K.height, f.K.width, CV_8UC3, const_cast<uint8_t*>(f.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

cv::Mat depthImage(const ape::sim::RgbdFrame& f, double near_m, double far_m) {
  cv::Mat out(f.K.height, f.K.width, CV_8UC3);
  for (int v = 0; v < f.K.height; ++v)
    for (int u = 0; u < f.K.width; ++u) {
      const float z = f.depth[f.index(u, v)];
      if (!std::isfinite(z)) {
        out.at<cv::Vec3b>(v, u) = cv::Vec3b(255, 0, 255);
        continue;
      }
      const double s = std::clamp((far_m - z) / (far_m - near_m), 0.0, 1.0);
      const auto g = static_cast<uint8_t>(std::lround(40 + 215 * s));
      out.at<cv::Vec3b>(v, u) = cv::Vec3b(g, g, g);
    }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"One view under each sensor profile, colour above depth, as a PNG"};
  std::string scene_name = "distractors", cell_text = "14,6", out = "sensor_profiles.png";
  int size = 192;
  uint64_t seed = 5;
  std::vector<std::string> sensors{"ideal", "d405", "d435"};
  app.add_option("--scene", scene_name, "a scene of config/scenes/ or a scene file")
      ->capture_default_str();
  app.add_option("--cell", cell_text, "x,y: the camera's cell")->capture_default_str();
  app.add_option("--size", size, "rendered width and height, px")->capture_default_str();
  app.add_option("--seed", seed, "the noise seed (the light of the episode)")->capture_default_str();
  app.add_option("--out", out, "the PNG to write")->capture_default_str();
  app.add_option("sensors", sensors, "profiles: names of config/sensors/ or files");
  CLI11_PARSE(app, argc, argv);
  try {
    const std::string pkg = ape::packageDirectory();
    const ape::ObjectLibrary lib = ape::ObjectLibrary::loadFile(pkg + "/config/objects.yaml");
    const ape::Scene scene = ape::loadSceneFile(
        ape::resolveShippedFile(scene_name, pkg, "scenes", "--scene", "a scene"), lib);
    ape::Cell2 cell;
    if (std::sscanf(cell_text.c_str(), "%d,%d", &cell.x, &cell.y) != 2)
      throw std::invalid_argument("--cell: expected x,y, got '" + cell_text + "'");
    if (size < 8 || size > 2048) throw std::invalid_argument("--size: must be 8..2048");

    std::vector<cv::Mat> columns;
    double near_m = 0.0, far_m = 0.0;
    for (const std::string& name : sensors) {
      ape::sim::SimOptions options;
      options.camera = ape::referenceCamera(scene.grid);
      options.camera.intrinsics = ape::sim::intrinsicsFromFootprint(
          size, size, 5.0 * scene.grid.cell_size_m, options.camera.height_m);
      options.sensor =
          ape::sim::loadSensorProfileFile(ape::sim::sensorProfilePath(name, pkg));
      auto sim = ape::sim::makeSceneSimulator(pkg + "/urdf/panda.urdf", options, scene, lib, seed);
      const ape::sim::MoveResult moved = sim->moveToCell(cell);
      if (!moved.success) throw std::invalid_argument("--cell: " + moved.message);
      const ape::sim::RgbdFrame f = sim->render();
      if (columns.empty()) {  // the depth scale: the first frame's range
        near_m = std::numeric_limits<double>::infinity();
        for (float z : f.depth)
          if (std::isfinite(z)) {
            near_m = std::min(near_m, double(z));
            far_m = std::max(far_m, double(z));
          }
        if (!(far_m > near_m)) far_m = near_m + 0.01;
      }
      cv::Mat column;
      cv::vconcat(colourImage(f), depthImage(f, near_m, far_m), column);
      cv::putText(column, options.sensor.name, cv::Point(6, 22), cv::FONT_HERSHEY_SIMPLEX, 0.7,
                  cv::Scalar(0, 0, 0), 2);
      columns.push_back(column);
      columns.push_back(cv::Mat(column.rows, 4, CV_8UC3, cv::Scalar(255, 255, 255)));
    }
    columns.pop_back();
    cv::Mat sheet;
    cv::hconcat(columns, sheet);
    if (!cv::imwrite(out, sheet)) throw std::runtime_error("cannot write '" + out + "'");
    std::cout << "wrote " << out << " (" << sheet.cols << " x " << sheet.rows << ")\n";
  } catch (const std::exception& e) {
    std::cerr << "ape_sensor_views: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
