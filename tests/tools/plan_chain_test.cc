#include "pathwarp/tools/plan_chain.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "pathwarp/planner/solver.h"
#include "pathwarp/tools/input_error.h"
#include "tools/car_scenario.h"
#include "tools/temp_dir.h"

namespace pathwarp {
namespace {

using ::pathwarp::testing::TempDir;

std::string Car(const std::string& guess) { return testing::CarScenarioYaml(guess); }

std::string ChainError(const std::string& path) {
  try {
    PlanScenarioFile(path);
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("not an InputError: ") + e.what();
  }
  return "";
}

TEST(PlanChainTest, PlansTheFromScenarioFirst) {
  TempDir dir;
  dir.Write("base.yaml", Car("[{until: 1, speed: 10}]"));
  const std::string path = dir.Write("next.yaml", Car("{from: base}"));
  Scenario scenario;
  const Plan plan = PlanScenarioFile(path, &scenario);
  EXPECT_EQ(scenario.name, "next");
  EXPECT_EQ(plan.scenario, "next");
  EXPECT_EQ(plan.coefficients.rows(), 2);
  EXPECT_EQ(plan.coefficients.cols(), 7);
  EXPECT_EQ(plan.states.cols(), 4);

  // next's initial guess is base's plan: the same problem, started from its
  // solution, converges at once to the same coefficients
  const Plan base = PlanScenarioFile((dir.path() / "base.yaml").string());
  ASSERT_EQ(base.summary.status, SolverStatus::kConverged) << base.summary.message;
  ASSERT_EQ(plan.summary.status, SolverStatus::kConverged) << plan.summary.message;
  std::printf("base: %d iterations; next, from base: %d\n", base.summary.iterations,
              plan.summary.iterations);
  EXPECT_GT(base.summary.iterations, 1);
  EXPECT_LE(plan.summary.iterations, 1);
  EXPECT_LT((plan.coefficients - base.coefficients).cwiseAbs().maxCoeff(),
            1e-6 * base.coefficients.cwiseAbs().maxCoeff())
      << "next\n"
      << plan.coefficients << "\nbase\n"
      << base.coefficients;
}

TEST(PlanChainTest, CycleIsAnInputError) {
  TempDir dir;
  const std::string a = dir.Write("a.yaml", Car("{from: b}"));
  const std::string b = dir.Write("b.yaml", Car("{from: a}"));
  const std::string message = ChainError(a);
  EXPECT_EQ(message.rfind(b + ": planner.initial_guess.from: cycle of initial guesses: ", 0), 0u)
      << message;
  EXPECT_NE(message.find(a + " -> " + b + " -> " + a), std::string::npos) << message;

  const std::string self = dir.Write("self.yaml", Car("{from: self}"));
  EXPECT_NE(ChainError(self).find("cycle"), std::string::npos) << ChainError(self);
}

TEST(PlanChainTest, BadFileInTheChainNamesThatFile) {
  TempDir dir;
  const std::string base = dir.Write("base.yaml", Car("[{until: 0.5, speed: 10}]"));
  const std::string path = dir.Write("next.yaml", Car("{from: base}"));
  const std::string message = ChainError(path);
  EXPECT_EQ(message.rfind(base + ":", 0), 0u) << message;
  EXPECT_NE(message.find("planner.initial_guess[0].until"), std::string::npos) << message;
}

}  // namespace
}  // namespace pathwarp
