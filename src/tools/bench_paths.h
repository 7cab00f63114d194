// Paths into the source tree for the benchmarks that load the URDF or a config file.
// cmake defines APE_SOURCE_DIR for each benchmark source that includes this.
#pragma once

#include <string>

namespace ape_bench {

inline std::string sourcePath(const std::string& relative) {
  return std::string(APE_SOURCE_DIR) + "/" + relative;
}

}  // namespace ape_bench
