// Where tests leave images "for looking at": the build tree's
// test_output/ folder (not a fixed path under /tmp, which every checkout and
// user would share).
#ifndef PATHWARP_TESTS_SIM_LOOK_AT_H_
#define PATHWARP_TESTS_SIM_LOOK_AT_H_

#include <filesystem>
#include <string>

namespace pathwarp::testing {

// PATHWARP_BINARY_DIR/test_output/NAME, the folder created
inline std::string LookAtPath(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(PATHWARP_BINARY_DIR) / "test_output";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

}  // namespace pathwarp::testing

#endif  // PATHWARP_TESTS_SIM_LOOK_AT_H_
