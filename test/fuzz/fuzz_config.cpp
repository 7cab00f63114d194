// libFuzzer target: the configuration loader (loadConfigurationString, as
// loadConfigurationFile after its file checks). Accepted: a configuration that validates
// again; refused: a ConfigError. Anything else is a finding.
#include "fuzz_common.h"

#include "active_pose_estimation/core/yaml_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const ape::Configuration c = ape::loadConfigurationString(text, "<fuzz>");
    c.validate();  // what the loader accepts is valid: this must not throw
  } catch (const ape::ConfigError&) {
  }
  return 0;
}
