// ape_calibrate: the error rates a sensor profile gives perception, on rendered frames
// against the ground truth, and the flip probability the beliefs should assume for it
// (calibration.h). With --write the profile file's `model` section is set to it, so that
// ape_experiment --sensor runs the models on what the sensor gives.
//
//   ape_calibrate --sensor d405                 # prints the rates as JSON
//   ape_calibrate --sensor d405 --write         # and writes model.cell_flip_probability
//   ape_calibrate --sensor d405 --config tilted.yaml   # at another camera (its camera section)
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "active_pose_estimation/config/configuration.h"
#include "calibration.h"
#include "package_files.h"


int main(int argc, char** argv) {
  CLI::App app{"Measure a sensor profile's perception error rates against the ground truth"};
  std::string sensor = "ideal", config_file, objects_file, urdf;
  ape::CalibrationSpec spec;
  bool write = false;
  app.add_option("--sensor", sensor, "a name of config/sensors/ or a profile file")
      ->capture_default_str();
  app.add_option("--config", config_file, "configuration (camera, grid, perception)");
  app.add_option("--objects", objects_file, "object library (default: config/objects.yaml)");
  app.add_option("--urdf", urdf, "the Panda URDF (default: urdf/panda.urdf)");
  app.add_option("--scenes", spec.scenes, "random scenes")->capture_default_str();
  app.add_option("--views", spec.views_per_scene, "views per scene")->capture_default_str();
  app.add_option("--seed", spec.seed, "scenes, views and the camera's episodes")
      ->capture_default_str();
  app.add_flag("--write", write, "write model.cell_flip_probability into the profile file");
  CLI11_PARSE(app, argc, argv);
  try {
    const std::string path = ape::sim::sensorProfilePath(sensor, ape::packageDirectory());
    const ape::sim::SensorProfile profile = ape::sim::loadSensorProfileFile(path);
    ape::Configuration config =
        config_file.empty() ? ape::Configuration() : ape::loadConfigurationFile(config_file);
    // Perception decides the voxels by the visibility the models assume with this sensor.
    ape::sim::adoptSensorModel(profile, &config.shared);
    if (objects_file.empty()) objects_file = ape::packageFile("config/objects.yaml", "--objects");
    if (urdf.empty()) urdf = ape::packageFile("urdf/panda.urdf", "--urdf");
    const ape::ObjectLibrary lib = ape::ObjectLibrary::loadFile(objects_file);
    const ape::ErrorRates r =
        ape::measureErrorRates(profile, config.shared, config.perception, lib, urdf, spec);
    const double p = ape::assumedFlipProbability(r);
    nlohmann::json j;
    j["sensor"] = profile.name;
    j["file"] = path;
    j["camera_px"] = {config.shared.camera.intrinsics.width, config.shared.camera.intrinsics.height};
    j["height_m"] = config.shared.camera.height_m;
    j["tilt_deg"] = config.shared.camera.tilt_deg;
    j["yaw_deg"] = config.shared.camera.yaw_deg;
    j["scenes"] = spec.scenes;
    j["views_per_scene"] = spec.views_per_scene;
    j["seed"] = spec.seed;
    j["cells"] = r.cells;
    j["cell_error_rate"] = r.cellErrorRate();
    j["voxels"] = r.voxels;
    j["voxel_error_rate"] = r.voxelErrorRate();
    j["binary"] = {{"tp", r.binary_tp}, {"fp", r.binary_fp}, {"fn", r.binary_fn},
                   {"tn", r.binary_tn}};
    j["cell_flip_probability"] = p;
    if (write) {
      std::ifstream in(path);
      std::stringstream text;
      text << in.rdbuf();
      std::ostringstream block;
      block.setf(std::ios::fixed);
      block.precision(2);
      block << "model:                          # ape_calibrate --sensor " << profile.name
            << " --scenes " << spec.scenes << " --views " << spec.views_per_scene << " --seed "
            << spec.seed << " (" << config.shared.camera.intrinsics.width << " x "
            << config.shared.camera.intrinsics.height << " px at " << config.shared.camera.height_m
            << " m";
      if (config.shared.camera.tilt_deg != 0.0 || config.shared.camera.yaw_deg != 0.0)
        block << ", tilt " << config.shared.camera.tilt_deg << " deg, yaw "
              << config.shared.camera.yaw_deg << " deg";
      block << ")\n";
      block.precision(4);
      block << "  # measured: " << r.cells_wrong << " of " << r.cells << " cells wrong ("
            << r.cellErrorRate() << "), " << r.voxels_wrong << " of " << r.voxels
            << " voxels wrong (" << r.voxelErrorRate() << ")\n";
      block.precision(3);
      block << "  cell_flip_probability: " << p
            << "        # the larger rate's upper 95 % bound, rounded up to 0.005, >= 0.01\n";
      const std::string updated = ape::withModelBlock(text.str(), block.str());
      ape::sim::loadSensorProfileString(updated, path);  // still a valid profile
      std::ofstream out(path, std::ios::trunc);
      out << updated;
      if (!out) throw std::runtime_error("cannot write '" + path + "'");
      j["written"] = path;
    }
    std::cout << j.dump() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "ape_calibrate: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
