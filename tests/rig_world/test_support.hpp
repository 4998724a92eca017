#pragma once
// Shared helpers of the rig_world tests: the models folder of the source tree.
#include <cstdlib>
#include <string>

namespace rig::world::test {

inline std::string models_dir() {
  const char* source = std::getenv("HILRIG_SOURCE_DIR");
  return std::string(source ? source : ".") + "/models";
}

}  // namespace rig::world::test
