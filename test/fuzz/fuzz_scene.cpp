// libFuzzer target: the scene loader (loadSceneString with the shipped object library).
// Accepted: a scene that validates again and whose ground truth can be drawn; refused: a
// ConfigError. Anything else is a finding.
#include "fuzz_common.h"

#include "active_pose_estimation/core/scene.h"
#include "active_pose_estimation/core/yaml_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const ape::ObjectLibrary& lib = ape_fuzz::library();
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const ape::Scene scene = ape::loadSceneString(text, lib, "<fuzz>");
    scene.validate(lib);  // a loaded scene is valid: this must not throw
    const ape::Grid2D truth = scene.groundTruth2D(lib);
    APE_FUZZ_CHECK(truth.size() == scene.grid.numCells());
  } catch (const ape::ConfigError&) {
  }
  return 0;
}
