// The process-wide MuJoCo settings pathwarp installs are scoped: the warning
// hook is restored to what it was, also when scopes nest.
#include "pathwarp/sim/mujoco_model.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <string>
#include <vector>

namespace pathwarp {
namespace {

std::vector<std::string> g_outer, g_inner;
void Outer(const char* msg) { g_outer.push_back(msg); }
void Inner(const char* msg) { g_inner.push_back(msg); }

TEST(ScopedMujocoWarningHandler, InstallsAndRestoresNested) {
  g_outer.clear();
  g_inner.clear();
  void (*const before)(const char*) = mju_user_warning;
  {
    const ScopedMujocoWarningHandler outer(Outer);
    EXPECT_EQ(mju_user_warning, &Outer);
    mju_warning("one");
    {
      const ScopedMujocoWarningHandler inner(Inner);
      mju_warning("two");
    }
    EXPECT_EQ(mju_user_warning, &Outer);
    mju_warning("three");
  }
  EXPECT_EQ(mju_user_warning, before);
  EXPECT_EQ(g_outer, (std::vector<std::string>{"one", "three"}));
  EXPECT_EQ(g_inner, (std::vector<std::string>{"two"}));
}

}  // namespace
}  // namespace pathwarp
