// Fixtures of the optimization stage's tests (path_cost_test.cc,
// path_envelope_test.cc, path_optimizer_test.cc).
#ifndef PATHWARP_TESTS_PLANNER_OPTIMIZER_FIXTURES_H_
#define PATHWARP_TESTS_PLANNER_OPTIMIZER_FIXTURES_H_

#include <Eigen/Core>
#include <random>
#include <vector>

#include "pathwarp/planner/path_integrator.h"
#include "pathwarp/planner/scenario.h"

namespace pathwarp::testing {

// coefficients of the scenario's piecewise-constant guess (forward, back,
// forward: two cusps), plus a random perturbation of every coefficient so
// that every term and input has a gradient
inline Eigen::VectorXd GuessWithNoise(const Scenario& s, const PathIntegrator& integ,
                                      double noise) {
  const int m = integ.num_inputs(), M = integ.basis().size();
  std::vector<double> breaks, speeds, rates;
  for (const GuessSegment& g : s.planner.initial_guess.segments) {
    breaks.push_back(g.until);
    speeds.push_back(g.speed);
    rates.push_back(0.3);
  }
  Eigen::VectorXd lambda(m * M);
  lambda.head(M) = integ.basis().ProjectPiecewiseConstant(breaks, speeds);
  for (int i = 1; i < m; ++i)
    lambda.segment(i * M, M) = integ.basis().ProjectPiecewiseConstant(breaks, rates);
  std::mt19937 rng(7);
  std::normal_distribution<double> normal(0, noise);
  for (int i = 0; i < lambda.size(); ++i) lambda[i] += normal(rng) * (i < M ? 10 : 0.1);
  return lambda;
}

// every term of planner.objective, each with its own weight
inline ObjectiveSettings AllTerms() {
  ObjectiveSettings w;
  w.length = 1;
  w.trailer_length = 0.5;
  w.cusps = 0.3;
  w.cusp_sharpness = 0.2;
  w.steering_effort = 0.1;
  w.peak_steering_rate = 0.05;
  return w;
}

}  // namespace pathwarp::testing

#endif  // PATHWARP_TESTS_PLANNER_OPTIMIZER_FIXTURES_H_
