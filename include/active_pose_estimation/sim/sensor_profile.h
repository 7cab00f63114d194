// A sensor profile: how the simulated RGB-D camera departs from an ideal pinhole camera, in
// its depth and in its colour. The geometry (resolution, field of view, height) is the shared
// `camera` section's and not the profile's, so one profile renders at any resolution: its
// depth noise uses the sensor's own focal length (the depth mode's, in the mode's pixels),
// not the rendered image's.
//
// The shipped profiles are config/sensors/<name>.yaml (`ideal`: the behaviour of every
// earlier release; `d405`, `d435`: two wrist stereo cameras in a named depth mode). The file
// format is doc/design.md's "Sensor profiles"; a profile is refused by field name when a
// value is outside its range.
//
// Units: metres, degrees, pixels as named; colours on the [0, 1] scale.
#pragma once

#include <array>
#include <string>

#include <yaml-cpp/yaml.h>

#include "active_pose_estimation/core/shared_options.h"

namespace ape::sim {

struct DepthProfile {
  // Gaussian depth noise independent of the range; used when there is no stereo model
  // (baseline_m == 0): the ideal profile's 1 mm.
  double constant_sigma_m = 0.001;

  // ---- active stereo (baseline_m > 0): depth z = f b / d from a disparity d in pixels
  double baseline_m = 0.0;        // between the two imagers, along the optical x axis
  double focal_px = 0.0;          // the depth mode's focal length, in that mode's pixels
  double subpixel_px = 0.0;       // RMS error of the disparity: sigma_z = z^2 s / (f b)
  double disparity_step_px = 0.0; // the disparity's quantisation (0: none)
  double lateral_sigma_px = 0.0;  // where a pixel's depth is measured, RMS, in mode pixels
  bool stereo_shadow = false;     // no return where the second imager does not see the point

  // ---- any sensor
  double depth_unit_m = 0.0;            // the depth image's quantisation (0: none)
  double min_range_m = 0.0;             // nearer (along z): no return
  double max_range_m = 10.0;            // farther: no return
  double max_incidence_deg = 90.0;      // between the ray and the surface normal; beyond: none
  double flying_pixel_probability = 0.0;  // a pixel at a depth edge takes a mixed depth
  double edge_jump_m = 0.005;           // a depth edge: a 4-neighbour this much nearer/farther

  bool stereo() const { return baseline_m > 0.0; }
  // The depth noise at depth z (m): the stereo formula, or constant_sigma_m.
  double sigmaAt(double z_m) const;
};

struct ColourProfile {
  double noise_sigma = 0.02;  // per pixel and channel, Gaussian
  // Lambertian shading: ambient + diffuse * max(0, n . l), with one directional light
  // whose elevation is drawn per episode, uniformly in [min, max] (90: straight above), at
  // a uniformly drawn azimuth.
  double ambient = 0.45;
  double diffuse = 0.55;
  double light_elevation_min_deg = 90.0;
  double light_elevation_max_deg = 90.0;
  bool cast_shadows = false;            // a point the light does not reach gets ambient only
  double white_balance_sigma = 0.0;     // per-episode gain per channel: 1 + N(0, sigma)
  double exposure_sigma = 0.0;          // per-episode gain of all channels: exp(N(0, sigma))
  double cube_value_sigma = 0.0;        // per cube: its brightness times 1 + N(0, sigma)
  double cube_saturation_sigma = 0.0;   // per cube: its saturation times 1 + N(0, sigma)
  // The colour image's offset from the depth image (depth-to-colour registration error), in
  // the sensor's colour pixels at colour_focal_px; rendered as the same angle.
  std::array<double, 2> registration_offset_px{0.0, 0.0};
  double colour_focal_px = 0.0;  // the colour mode's focal length (needed for an offset)
};

// How far the camera pose that TF reports is from the true one (standard deviations per
// axis): a hand-eye calibration error drawn per episode, and a repeatability error drawn per
// move. Used only where the arm's errors are switched on (SimOptions::arm_error).
struct ArmProfile {
  double hand_eye_sigma_m = 0.0;
  double hand_eye_sigma_deg = 0.0;
  double repeatability_sigma_m = 0.0;
  double repeatability_sigma_deg = 0.0;
  bool any() const {
    return hand_eye_sigma_m > 0 || hand_eye_sigma_deg > 0 || repeatability_sigma_m > 0 ||
           repeatability_sigma_deg > 0;
  }
};

// What the estimators' models should assume of this sensor, measured by ape_calibrate on
// rendered frames against the truth (0: not measured; the configuration's value stands).
struct ModelProfile {
  double cell_flip_probability = 0.0;  // the configuration's error.cell_flip_probability
};

struct SensorProfile {
  std::string name = "ideal";
  std::string depth_mode;  // e.g. "848x480": what the depth values stand for
  DepthProfile depth;
  ColourProfile colour;
  ArmProfile arm;
  ModelProfile model;
  // Throws std::invalid_argument naming the field ("depth.subpixel_px: must be > 0").
  void validate() const;
};

// What the estimators' models assume of `profile`, written into `shared`: its measured error
// rate (model.cell_flip_probability, when measured) and where its depth returns points (the
// visibility rule's min_depth_m / max_depth_m: the depth mode's range; stereo_baseline_m: the
// baseline when the profile has a stereo shadow). The ideal profile's (no error rate, 0 to
// 10 m, no second imager) changes nothing at a table's distances.
void adoptSensorModel(const SensorProfile& profile, SharedOptions* shared);

// The focal length in pixels of a mode `width_px` wide with a horizontal field of view.
double focalFromFov(int width_px, double hfov_deg);

// A profile from YAML (the file format above); `origin` names the source in errors. Throws
// ConfigError (core/yaml_util.h) for an unknown key, a wrong type or a value out of range.
SensorProfile parseSensorProfile(const YAML::Node& root, const std::string& origin);
SensorProfile loadSensorProfileString(const std::string& text, const std::string& origin);
SensorProfile loadSensorProfileFile(const std::string& path);

// Where a sensor given by name or path is: an existing file as given, else a bare name
// (no '/') as <package_dir>/config/sensors/<name>.yaml. Throws std::invalid_argument saying
// what it tried.
std::string sensorProfilePath(const std::string& name_or_path, const std::string& package_dir);

}  // namespace ape::sim
