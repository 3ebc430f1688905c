#pragma once
// The bundled demo model the benchmarks run (STAIRNET_DEMO_MODEL overrides it; scripts/bench.sh
// sets it).
#include <cstdlib>
#include <string>

namespace stairnet {
namespace bench {

inline std::string demoModelPath() {
  const char* path = std::getenv("STAIRNET_DEMO_MODEL");
  return path && *path ? path : STAIRNET_SOURCE_DIR "/models/stairnet_v3_demo.onnx";
}

}  // namespace bench
}  // namespace stairnet
