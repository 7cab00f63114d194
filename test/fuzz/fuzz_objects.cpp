// libFuzzer target: the object library loader (ObjectLibrary::loadString, as loadFile after
// its file checks). Accepted: a library whose every shape has 8 orientations on at most
// 5 x 5 x 5 cells; refused: a ConfigError. Anything else is a finding.
#include "fuzz_common.h"

#include "active_pose_estimation/core/yaml_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const ape::ObjectLibrary lib = ape::ObjectLibrary::loadString(text, "<fuzz>");
    APE_FUZZ_CHECK(!lib.shapes().empty());
    for (const ape::Shape& s : lib.shapes()) {
      APE_FUZZ_CHECK(lib.contains(s.name()));
      for (int o = 0; o < ape::Shape::kNumOrientations; ++o)
        for (const ape::Cell3& c : s.orientation(o).cells)
          APE_FUZZ_CHECK(c.x >= 0 && c.y >= 0 && c.z >= 0 && c.x < 5 && c.y < 5 && c.z < 5);
    }
  } catch (const ape::ConfigError&) {
  }
  return 0;
}
