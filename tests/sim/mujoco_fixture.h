// Test fixture for MuJoCo tests (in the spirit of MuJoCo's test/fixture.h):
// any warning MuJoCo raises through mju_user_warning fails the test.
#ifndef PATHWARP_TESTS_SIM_MUJOCO_FIXTURE_H_
#define PATHWARP_TESTS_SIM_MUJOCO_FIXTURE_H_

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <optional>
#include <string>
#include <vector>

#include "pathwarp/sim/mujoco_model.h"

namespace pathwarp::testing {

class MuJoCoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    Sink() = &warnings_;
    hook_.emplace([](const char* msg) {
      if (Sink()) Sink()->push_back(msg);
    });
  }
  void TearDown() override {
    for (const std::string& w : warnings_) ADD_FAILURE() << "MuJoCo warning: " << w;
    hook_.reset();  // the hook found before the test
    Sink() = nullptr;
  }
  std::vector<std::string> warnings_;

 private:
  std::optional<ScopedMujocoWarningHandler> hook_;
  static std::vector<std::string>*& Sink() {
    static std::vector<std::string>* sink = nullptr;
    return sink;
  }
};

}  // namespace pathwarp::testing

#endif  // PATHWARP_TESTS_SIM_MUJOCO_FIXTURE_H_
