// Randomized planning problems for the benchmark (issue 10, item 7): a fixed
// seed gives the same problems on every machine and standard library (the
// random numbers come from std::mt19937_64, whose output the standard fixes,
// turned into numbers by the generator's own arithmetic, not by std::
// distributions, which differ between libraries).
//
// Families (every problem feasible in principle: start and goal states pass
// CheckState with a clearance of two planner margins, the goal is reachable
// from an open side, bays and gaps are wider than the body plus a margin):
//   tt-dock            the paper's tractor-trailer (inches, steering 30, jackknife
//                      60 deg, 28 collision points, 20 harmonics) backing into
//                      the bay of a U-shaped dock at a random position and
//                      width, from a random pose in the yard in front of it
//   stt-dock           the same with the steerable trailer (all limits 30 deg,
//                      15 harmonics)
//   car-parallel       the car of car-parallel-park (metres, steering 35 deg)
//                      parking in a gap between cars parked along a kerb, from
//                      the street, facing either way
//   car-perpendicular  the same car parking in a bay between cars parked at
//                      right angles to a kerb, forwards or backwards
//   tt2-open           the two-trailer truck of tt2-turn (steering 30, jackknife
//                      60 deg) doing lane changes, U-turns and reversing in
//                      open space, from a random pose
//   wall               a long wall straight across the straight line from start
//                      to goal (the paper's admitted failure): the car on even
//                      indices, the tractor-trailer on odd ones
// planner.initial_guess is left empty (the planner's default guess),
// planner.max_iterations is 100.
#ifndef PATHWARP_TESTS_BENCHMARKS_PROBLEM_GENERATOR_H_
#define PATHWARP_TESTS_BENCHMARKS_PROBLEM_GENERATOR_H_

#include <cstdint>
#include <string>
#include <vector>

#include "pathwarp/planner/scenario.h"

namespace pathwarp::bench {

struct GeneratedProblem {
  std::string family;  // one of ProblemFamilies()
  int index = 0;       // 0-based within the family
  Scenario scenario;   // name "<family>-<index, 3 digits>"
};

// The family names, in the order GenerateProblems lists them.
const std::vector<std::string>& ProblemFamilies();

// `per_family` problems of every family (family by family, index by index).
// Problem (family, index) depends only on seed, family and index, so the
// first problems of a larger set are the problems of a smaller one.
std::vector<GeneratedProblem> GenerateProblems(uint64_t seed, int per_family);

// One problem. Throws std::invalid_argument for an unknown family and
// std::runtime_error when no feasible start and goal were found (a bug in
// the generator).
GeneratedProblem GenerateProblem(uint64_t seed, const std::string& family, int index);

}  // namespace pathwarp::bench

#endif  // PATHWARP_TESTS_BENCHMARKS_PROBLEM_GENERATOR_H_
