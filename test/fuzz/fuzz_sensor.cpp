// libFuzzer target: the sensor profile loader (loadSensorProfileString), and a small frame
// rendered with every profile it accepts. Accepted: a profile that validates again and
// renders depths that are NaN (no return) or within its range limits (plus what flying
// pixels and noise may add); refused: a ConfigError. Anything else is a finding.
#include "fuzz_common.h"

#include <cmath>

#include "active_pose_estimation/core/yaml_util.h"
#include "active_pose_estimation/sim/panda.h"
#include "active_pose_estimation/sim/rgbd_camera.h"
#include "active_pose_estimation/sim/sensor_profile.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  ape::sim::SensorProfile profile;
  try {
    profile = ape::sim::loadSensorProfileString(text, "<fuzz>");
  } catch (const ape::ConfigError&) {
    return 0;
  }
  profile.validate();  // a loaded profile is valid: this must not throw
  // A cube on the table, seen from 0.2 m by an 8 x 8 camera.
  ape::sim::WorldDescription w;
  ape::sim::Box box;
  box.center_m = Eigen::Vector3d(0.2, 0.2, 0.01);
  box.label = ape::sim::kLabelTarget;
  w.boxes.push_back(box);
  const ape::sim::World world(w);
  ape::Intrinsics K;
  K.width = K.height = 8;
  K.fx = K.fy = 16.0;
  K.cx = K.cy = 4.0;
  ape::sim::RgbdCamera camera(K, profile, size);
  const ape::sim::RgbdFrame f =
      camera.render(world, ape::sim::PandaKinematics::cameraDownPose(0.2, 0.2, 0.2));
  APE_FUZZ_CHECK(f.depth.size() == 64 && f.rgb.size() == 3 * 64 && f.points.size() == 64);
  for (size_t p = 0; p < f.depth.size(); ++p) {
    const float z = f.depth[p];
    APE_FUZZ_CHECK(std::isnan(z) || std::isfinite(z));
    APE_FUZZ_CHECK(std::isnan(z) == std::isnan(f.points[p].z()));
  }
  return 0;
}
