#include "active_pose_estimation/sim/sensor_profile.h"

#include <cmath>
#include <stdexcept>

#include "active_pose_estimation/core/yaml_util.h"

namespace ape::sim {

double DepthProfile::sigmaAt(double z_m) const {
  if (!stereo()) return constant_sigma_m;
  return z_m * z_m * subpixel_px / (focal_px * baseline_m);
}

void adoptSensorModel(const SensorProfile& profile, SharedOptions* shared) {
  profile.validate();
  if (profile.model.cell_flip_probability > 0.0)
    shared->error.cell_flip_probability = profile.model.cell_flip_probability;
  VisibilityOptions& v = shared->visibility;
  v.min_depth_m = profile.depth.min_range_m;
  v.max_depth_m = profile.depth.max_range_m;
  v.stereo_baseline_m = profile.depth.stereo_shadow ? profile.depth.baseline_m : 0.0;
}

double focalFromFov(int width_px, double hfov_deg) {
  if (width_px < 1) throw std::invalid_argument("width_px: must be >= 1");
  if (!(hfov_deg > 0.0 && hfov_deg < 180.0))
    throw std::invalid_argument("hfov_deg: must be in (0, 180)");
  return 0.5 * width_px / std::tan(0.5 * hfov_deg * M_PI / 180.0);
}

void SensorProfile::validate() const {
  auto fail = [](const std::string& field, const std::string& why) {
    throw std::invalid_argument(field + ": " + why);
  };
  auto finite_at_least = [&](double v, double lo, const std::string& field) {
    if (!std::isfinite(v) || !(v >= lo)) fail(field, "must be a finite number >= " + std::to_string(lo));
  };
  auto share = [&](double v, const std::string& field) {
    if (!(v >= 0.0 && v <= 1.0)) fail(field, "must be in [0, 1]");
  };
  if (name.empty()) fail("name", "must not be empty");
  const DepthProfile& d = depth;
  finite_at_least(d.constant_sigma_m, 0.0, "depth.constant_sigma_m");
  finite_at_least(d.baseline_m, 0.0, "depth.baseline_m");
  if (d.stereo()) {
    if (!std::isfinite(d.focal_px) || !(d.focal_px > 0.0))
      fail("depth.mode", "a stereo profile (baseline_m > 0) needs its depth mode's focal length");
    if (!std::isfinite(d.subpixel_px) || !(d.subpixel_px > 0.0))
      fail("depth.subpixel_px", "must be > 0 for a stereo profile");
  }
  finite_at_least(d.disparity_step_px, 0.0, "depth.disparity_step_px");
  finite_at_least(d.lateral_sigma_px, 0.0, "depth.lateral_sigma_px");
  if (d.lateral_sigma_px > 0.0 && !(d.focal_px > 0.0))
    fail("depth.lateral_sigma_px", "needs the depth mode (its focal length)");
  if (d.stereo_shadow && !d.stereo()) fail("depth.stereo_shadow", "needs baseline_m > 0");
  finite_at_least(d.depth_unit_m, 0.0, "depth.depth_unit_m");
  finite_at_least(d.min_range_m, 0.0, "depth.min_range_m");
  if (!std::isfinite(d.max_range_m) || !(d.max_range_m > d.min_range_m))
    fail("depth.max_range_m", "must be finite and > min_range_m");
  if (!(d.max_incidence_deg > 0.0 && d.max_incidence_deg <= 90.0))
    fail("depth.max_incidence_deg", "must be in (0, 90]");
  share(d.flying_pixel_probability, "depth.flying_pixel_probability");
  if (!std::isfinite(d.edge_jump_m) || !(d.edge_jump_m > 0.0))
    fail("depth.edge_jump_m", "must be a finite number > 0");

  const ColourProfile& c = colour;
  finite_at_least(c.noise_sigma, 0.0, "colour.noise_sigma");
  finite_at_least(c.ambient, 0.0, "colour.ambient");
  finite_at_least(c.diffuse, 0.0, "colour.diffuse");
  if (!(c.ambient + c.diffuse > 0.0)) fail("colour.ambient", "ambient + diffuse must be > 0");
  if (!(c.light_elevation_min_deg > 0.0 && c.light_elevation_min_deg <= 90.0))
    fail("colour.light_elevation_deg", "must be in (0, 90]");
  if (!(c.light_elevation_max_deg >= c.light_elevation_min_deg && c.light_elevation_max_deg <= 90.0))
    fail("colour.light_elevation_deg", "must be [min, max] with min <= max <= 90");
  finite_at_least(c.white_balance_sigma, 0.0, "colour.white_balance_sigma");
  finite_at_least(c.exposure_sigma, 0.0, "colour.exposure_sigma");
  finite_at_least(c.cube_value_sigma, 0.0, "colour.cube_value_sigma");
  finite_at_least(c.cube_saturation_sigma, 0.0, "colour.cube_saturation_sigma");
  for (double o : c.registration_offset_px)
    if (!std::isfinite(o) || std::abs(o) > 16.0)
      fail("colour.registration_offset_px", "must be finite, at most 16 px each");
  finite_at_least(c.colour_focal_px, 0.0, "colour.mode");
  if (!(model.cell_flip_probability >= 0.0 && model.cell_flip_probability < 0.5))
    fail("model.cell_flip_probability", "must be in [0, 0.5) (0: not measured)");
  const ArmProfile& a = arm;
  finite_at_least(a.hand_eye_sigma_m, 0.0, "arm.hand_eye_sigma_m");
  finite_at_least(a.hand_eye_sigma_deg, 0.0, "arm.hand_eye_sigma_deg");
  finite_at_least(a.repeatability_sigma_m, 0.0, "arm.repeatability_sigma_m");
  finite_at_least(a.repeatability_sigma_deg, 0.0, "arm.repeatability_sigma_deg");
  if (a.hand_eye_sigma_m > 0.05 || a.repeatability_sigma_m > 0.05)
    fail("arm", "a position error above 5 cm per axis is no calibration error");
  if (a.hand_eye_sigma_deg > 10.0 || a.repeatability_sigma_deg > 10.0)
    fail("arm", "a rotation error above 10 deg per axis is no calibration error");
  if ((c.registration_offset_px[0] != 0.0 || c.registration_offset_px[1] != 0.0) &&
      !(c.colour_focal_px > 0.0))
    fail("colour.registration_offset_px", "needs the colour mode (its focal length)");
}

namespace {

// A mode {width_px, height_px, hfov_deg}: its focal length, and "WxH" in *name.
double readMode(const YAML::Node& parent, const std::string& path, const std::string& origin,
                std::string* name) {
  const YAML::Node m = parent["mode"];
  if (!m) return 0.0;
  const std::string field = path + ".mode";
  checkKeys(m, {"width_px", "height_px", "hfov_deg"}, field, origin);
  int width = 0, height = 0;
  double hfov = 0.0;
  readField(m, "width_px", field, origin, &width);
  readField(m, "height_px", field, origin, &height);
  readField(m, "hfov_deg", field, origin, &hfov);
  if (width < 1 || height < 1)
    throw ConfigError(origin, field, "width_px and height_px must be >= 1");
  if (!(hfov > 0.0 && hfov < 180.0)) throw ConfigError(origin, field + ".hfov_deg", "must be in (0, 180)");
  if (name) *name = std::to_string(width) + "x" + std::to_string(height);
  return focalFromFov(width, hfov);
}

// [min, max] or a single number.
void readRange(const YAML::Node& node, const std::string& key, const std::string& path,
               const std::string& origin, double* lo, double* hi) {
  const YAML::Node v = node[key];
  if (!v) return;
  const std::string field = path + "." + key;
  if (v.IsScalar()) {
    readField(node, key, path, origin, lo);
    *hi = *lo;
    return;
  }
  if (!v.IsSequence() || v.size() != 2)
    throw ConfigError(origin, field, "expected a number or [min, max]");
  for (int i = 0; i < 2; ++i) {
    try {
      (i == 0 ? *lo : *hi) = v[i].as<double>();
    } catch (const YAML::Exception&) {
      throw ConfigError(origin, field, "expected numbers");
    }
    if (!std::isfinite(i == 0 ? *lo : *hi)) throw ConfigError(origin, field, "must be finite");
  }
}

}  // namespace

SensorProfile parseSensorProfile(const YAML::Node& root, const std::string& origin) {
  checkKeys(root, {"name", "depth", "colour", "arm", "model"}, "", origin);
  SensorProfile p;
  readField(root, "name", "", origin, &p.name);
  if (const YAML::Node d = root["depth"]) {
    checkKeys(d,
              {"mode", "constant_sigma_m", "baseline_m", "subpixel_px", "disparity_step_px",
               "lateral_sigma_px", "stereo_shadow", "depth_unit_m", "min_range_m", "max_range_m",
               "max_incidence_deg", "flying_pixel_probability", "edge_jump_m"},
              "depth", origin);
    DepthProfile& o = p.depth;
    o.focal_px = readMode(d, "depth", origin, &p.depth_mode);
    readField(d, "constant_sigma_m", "depth", origin, &o.constant_sigma_m);
    readField(d, "baseline_m", "depth", origin, &o.baseline_m);
    readField(d, "subpixel_px", "depth", origin, &o.subpixel_px);
    readField(d, "disparity_step_px", "depth", origin, &o.disparity_step_px);
    readField(d, "lateral_sigma_px", "depth", origin, &o.lateral_sigma_px);
    readField(d, "stereo_shadow", "depth", origin, &o.stereo_shadow);
    readField(d, "depth_unit_m", "depth", origin, &o.depth_unit_m);
    readField(d, "min_range_m", "depth", origin, &o.min_range_m);
    readField(d, "max_range_m", "depth", origin, &o.max_range_m);
    readField(d, "max_incidence_deg", "depth", origin, &o.max_incidence_deg);
    readField(d, "flying_pixel_probability", "depth", origin, &o.flying_pixel_probability);
    readField(d, "edge_jump_m", "depth", origin, &o.edge_jump_m);
  }
  if (const YAML::Node c = root["colour"]) {
    checkKeys(c,
              {"mode", "noise_sigma", "ambient", "diffuse", "light_elevation_deg", "cast_shadows",
               "white_balance_sigma", "exposure_sigma", "cube_value_sigma",
               "cube_saturation_sigma", "registration_offset_px"},
              "colour", origin);
    ColourProfile& o = p.colour;
    o.colour_focal_px = readMode(c, "colour", origin, nullptr);
    readField(c, "noise_sigma", "colour", origin, &o.noise_sigma);
    readField(c, "ambient", "colour", origin, &o.ambient);
    readField(c, "diffuse", "colour", origin, &o.diffuse);
    readRange(c, "light_elevation_deg", "colour", origin, &o.light_elevation_min_deg,
              &o.light_elevation_max_deg);
    readField(c, "cast_shadows", "colour", origin, &o.cast_shadows);
    readField(c, "white_balance_sigma", "colour", origin, &o.white_balance_sigma);
    readField(c, "exposure_sigma", "colour", origin, &o.exposure_sigma);
    readField(c, "cube_value_sigma", "colour", origin, &o.cube_value_sigma);
    readField(c, "cube_saturation_sigma", "colour", origin, &o.cube_saturation_sigma);
    readRange(c, "registration_offset_px", "colour", origin, &o.registration_offset_px[0],
              &o.registration_offset_px[1]);
  }
  if (const YAML::Node a = root["arm"]) {
    checkKeys(a,
              {"hand_eye_sigma_m", "hand_eye_sigma_deg", "repeatability_sigma_m",
               "repeatability_sigma_deg"},
              "arm", origin);
    readField(a, "hand_eye_sigma_m", "arm", origin, &p.arm.hand_eye_sigma_m);
    readField(a, "hand_eye_sigma_deg", "arm", origin, &p.arm.hand_eye_sigma_deg);
    readField(a, "repeatability_sigma_m", "arm", origin, &p.arm.repeatability_sigma_m);
    readField(a, "repeatability_sigma_deg", "arm", origin, &p.arm.repeatability_sigma_deg);
  }
  if (const YAML::Node m = root["model"]) {
    checkKeys(m, {"cell_flip_probability"}, "model", origin);
    readField(m, "cell_flip_probability", "model", origin, &p.model.cell_flip_probability);
  }
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(origin, "profile", e.what());
  }
  return p;
}

SensorProfile loadSensorProfileString(const std::string& text, const std::string& origin) {
  return parseSensorProfile(parseYamlString(text, origin), origin);
}

SensorProfile loadSensorProfileFile(const std::string& path) {
  return parseSensorProfile(parseYamlFile(path), path);
}

std::string sensorProfilePath(const std::string& name_or_path, const std::string& package_dir) {
  return resolveShippedFile(name_or_path, package_dir, "sensors", "sensor", "a profile");
}

}  // namespace ape::sim
