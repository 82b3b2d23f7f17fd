#include "pathwarp/tools/plan_chain.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "pathwarp/planner/dense_check.h"
#include "pathwarp/planner/plan.h"
#include "pathwarp/planner/solver.h"
#include "pathwarp/planner/vehicle_model.h"
#include "pathwarp/tools/input_error.h"
#include "tools/car_scenario.h"
#include "tools/temp_dir.h"

namespace pathwarp {
namespace {

// A time limit no run reaches: these tests check the method, never the clock
// (the sanitizer build runs them 20 times slower; timing is in benchmarks).
constexpr double kTestTimeLimitS = 600;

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

// the adjustment (pathwarp plan --optimize) reaches the top scenario only:
// the `from` scenario is planned as it is written; an adjustment that leaves
// the scenario invalid is an InputError naming the file
TEST(PlanChainTest, AdjustmentReachesTheTopScenarioOnly) {
  TempDir dir;
  dir.Write("base.yaml", Car("[{until: 1, speed: 10}]"));
  const std::string path = dir.Write("next.yaml", Car("{from: base}"));
  std::vector<std::string> adjusted;
  Scenario scenario;
  const Plan plan = PlanScenarioFile(path, &scenario, [&](Scenario* s) {
    adjusted.push_back(s->name);
    s->planner.max_iterations = 77;
  });
  EXPECT_EQ(adjusted, std::vector<std::string>{"next"});
  EXPECT_EQ(scenario.planner.max_iterations, 77);
  // next starts from base's unadjusted plan, so it converges at once as above
  ASSERT_EQ(plan.summary.status, SolverStatus::kConverged) << plan.summary.message;
  EXPECT_LE(plan.summary.iterations, 1);

  std::string message;
  try {
    PlanScenarioFile(path, nullptr, [](Scenario* s) { s->planner.tolerance = -1; });
  } catch (const InputError& e) {
    message = e.what();
  }
  EXPECT_EQ(message.rfind(path + ": planner.tolerance: expected a positive number", 0), 0u)
      << message;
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

// The shipped scenario NAME with the time limit of the tests and, unless
// `guess` is empty, its initial guess replaced by `guess`.
std::string WithGuess(const std::string& name, const std::string& guess) {
  std::istringstream in(
      testing::ReadAll(std::string(PATHWARP_SOURCE_DIR) + "/scenarios/" + name + ".yaml"));
  std::string out, line;
  bool in_guess = false;
  while (std::getline(in, line)) {
    if (!guess.empty() && line.rfind("  initial_guess:", 0) == 0) {
      out += "  initial_guess: " + guess + "\n";
      in_guess = true;
      continue;
    }
    if (in_guess && line.rfind("    - ", 0) == 0) continue;
    in_guess = false;
    out += line + "\n";
    if (line == "planner:") {
      out += "  time_limit: " + std::to_string(static_cast<int>(kTestTimeLimitS)) + "\n";
    }
  }
  return out;
}

// The paper's chain (section 5): the collision case started from the
// limits case's result, for the tractor-trailer and the steerable trailer.
// The plan converges, and is certified free of overlap between its samples.
void ExpectPaperChainConverges(const std::string& limits, const std::string& collision) {
  TempDir dir;
  dir.Write(limits + ".yaml", WithGuess(limits, ""));
  const std::string path =
      dir.Write(collision + ".yaml", WithGuess(collision, "{from: " + limits + "}"));
  Scenario scenario;
  const Plan plan = PlanScenarioFile(path, &scenario);
  ASSERT_EQ(plan.summary.status, SolverStatus::kConverged) << plan.summary.message;
  std::printf("%s from %s: seed %s, %d iterations\n", collision.c_str(), limits.c_str(),
              plan.seed.c_str(), plan.summary.iterations);
  ASSERT_FALSE(plan.attempts.empty());
  EXPECT_EQ(plan.attempts[0].seed, "from:" + limits);  // the limits result was tried first
  std::printf("  first attempt: %s\n", plan.attempts[0].message.c_str());
  const DenseCheckResult d = DenseCheck(scenario, TractorTrailerModel(scenario.vehicle),
                                        StackedCoefficients(plan.coefficients));
  EXPECT_TRUE(d.CollisionFree()) << d.worst << " / bound " << d.min_clearance_bound;
  EXPECT_LE(d.max_limit_excursion, scenario.planner.tolerance);
}

TEST(PlanChainTest, PaperChainTractorTrailer) {
  ExpectPaperChainConverges("tt-dock-limits", "tt-dock-collision");
}

TEST(PlanChainTest, PaperChainSteerableTrailer) {
  ExpectPaperChainConverges("stt-dock-limits", "stt-dock-collision");
}

}  // namespace
}  // namespace pathwarp
