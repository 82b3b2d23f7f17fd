// Impossible problems (issue 10, item 6): a goal enclosed by obstacles, a
// goal beyond the limits, a start boxed in. `pathwarp plan` ends with exit 2,
// one status line saying what was searched and why nothing was found, and a
// plan.json with that status; within planner.time_limit (the process is
// bounded here by a generous outer limit, not timed).
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tools/temp_dir.h"

namespace pathwarp {
namespace {

struct Outcome {
  int code = -1;
  std::string out;
  nlohmann::json plan;
};

const char* kCar = R"(name: impossible
units: m
vehicle:
  tractor: {wheelbase: 2.7, length: 4.5, width: 1.8, rear_overhang: 0.9, wheel_radius: 0.32, track: 1.55}
limits: {steering: 35}
collision_points: 16
planner: {harmonics: 10, time_limit: 5}
)";

Outcome Plan(const std::string& extra) {
  testing::TempDir tmp;
  const std::string file = tmp.Write("impossible.yaml", std::string(kCar) + extra);
  const std::string out = (tmp.path() / "stdout.txt").string();
  // `timeout` guards against a hang (exit 124); the planner's own limit is 5 s
  const std::string cmd = "timeout 120 " + std::string(PATHWARP_BINARY_DIR) +
                          "/bin/pathwarp plan " + file + " -o " + (tmp.path() / "out").string() +
                          " > " + out + " 2>&1";
  const int status = std::system(cmd.c_str());
  Outcome o;
  o.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(out);
  std::stringstream ss;
  ss << in.rdbuf();
  o.out = ss.str();
  std::ifstream plan(tmp.path() / "out" / "plan.json");
  if (plan) o.plan = nlohmann::json::parse(plan, nullptr, false);
  return o;
}

std::string FirstLine(const std::string& s) { return s.substr(0, s.find('\n')); }

TEST(ImpossibleProblem, EnclosedGoalIsExitTwoWithTheSearchsReason) {
  const Outcome o = Plan(R"(start: {x: -10, y: 0, heading: 0}
goal: {x: 10, y: 0, heading: 0}
obstacles:
  - [[4, -6], [16, -6], [16, -5], [4, -5]]
  - [[4, 5], [16, 5], [16, 6], [4, 6]]
  - [[4, -5], [5, -5], [5, 5], [4, 5]]
  - [[15, -5], [16, -5], [16, 5], [15, 5]]
)");
  EXPECT_EQ(o.code, 2) << o.out;
  const std::string line = FirstLine(o.out);
  EXPECT_NE(line.find("no seed converged: search-greedy: infeasible (search: no corridor"),
            std::string::npos)
      << line;
  EXPECT_NE(line.find("; search: infeasible (search: no corridor"), std::string::npos) << line;
  ASSERT_TRUE(o.plan.is_object()) << o.out;
  EXPECT_NE(o.plan["status"], "converged");
  EXPECT_EQ(o.plan["search"]["found"], false);
  EXPECT_EQ(o.plan["search"]["nodes"], 0);
}

TEST(ImpossibleProblem, GoalBeyondTheSteeringLimitIsExitTwo) {
  const Outcome o = Plan(R"(start: {x: 0, y: 0, heading: 0}
goal: {x: 10, y: 0, heading: 0, steering: 40}
)");
  EXPECT_EQ(o.code, 2) << o.out;
  EXPECT_NE(FirstLine(o.out).find("infeasible (goal: infeasible: steering"), std::string::npos)
      << o.out;
  EXPECT_EQ(o.plan["status"], "infeasible");
}

TEST(ImpossibleProblem, BoxedInStartIsExitTwo) {
  // a box hugging the car: nothing can move without touching it
  const Outcome o = Plan(R"(start: {x: 0, y: 0, heading: 0}
goal: {x: 20, y: 0, heading: 0}
obstacles:
  - [[-1.2, -1.2], [3.9, -1.2], [3.9, -1.0], [-1.2, -1.0]]
  - [[-1.2, 1.0], [3.9, 1.0], [3.9, 1.2], [-1.2, 1.2]]
  - [[-1.2, -1.0], [-1.0, -1.0], [-1.0, 1.0], [-1.2, 1.0]]
  - [[3.7, -1.0], [3.9, -1.0], [3.9, 1.0], [3.7, 1.0]]
)");
  EXPECT_EQ(o.code, 2) << o.out;
  const std::string line = FirstLine(o.out);
  EXPECT_NE(line.find("no seed converged: search-greedy: infeasible"), std::string::npos) << line;
  EXPECT_NE(line.find("; search: infeasible"), std::string::npos) << line;
  EXPECT_NE(o.plan["status"], "converged");
}

}  // namespace
}  // namespace pathwarp
